#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "hhpso/detail/format.hpp"  // printable
#include "hhpso/limits.hpp"

namespace hhpso::detail {

/// Parse a JSON document the library reads (scenario, result, vehicle profile) under the
/// document limits of hhpso::Limits: its size, UTF-8 text, nesting depth, items of one list
/// and values in all, checked while parsing so that no document can exhaust the stack or the
/// memory; NaN/Infinity tokens and numbers that overflow are malformed. Errors are
/// InvalidInput naming `what` ("scenario document") or the field where parsing failed.
/// `max_list_items` bounds one list (a result's history holds one entry per iteration).
nlohmann::json parse_json_document(const std::string& text, const std::string& what,
                                   std::size_t max_list_items = Limits::kMaxJsonArrayItems);

/// The whole content of a document file (scenario, vehicle profile), at most
/// Limits::kMaxDocumentBytes long. InvalidInput naming the file (as `what`, e.g. "scenario
/// file") when it cannot be read or is not a regular file: a FIFO or a device would block
/// or never end.
std::string read_document_file(const std::string& path, const std::string& what);


}  // namespace hhpso::detail
