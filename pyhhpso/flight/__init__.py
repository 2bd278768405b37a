"""Plans flown on the ODE-simulated quadrotor: :mod:`.sim` (one flight and its report),
:mod:`.mission` (the paper's replanning mission), :mod:`.serve` (the simulator as a process
driven over LCM) and :mod:`.lcm_state` (the vehicle state published on LCM)."""
