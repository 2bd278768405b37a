"""Reading and writing: :mod:`.files` (waypoint files and reading text), :mod:`.atomic`
(atomic writes, the outputs of a command), :mod:`.crazyflie` (the Crazyflie firmware's
polynomials) and :mod:`.lcm` (plans and trajectories on LCM).

The names of :mod:`.files` are this package's too (``pyhhpso.io.Outputs``,
``pyhhpso.io.read_waypoints``): they were the module ``pyhhpso.io`` before it became a
package, and code written against it keeps working.
"""

from .files import *  # noqa: F401,F403
from .files import __all__
