#pragma once
// A small writer for flat JSON objects (summary.json of specimens and runs,
// SPEC §15): an ordered list of key -> number | integer | string | boolean |
// array of numbers. Non-finite numbers are written as null (JSON has no inf).
#include <cstdint>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace dfmdem {

using JsonValue = std::variant<double, std::int64_t, std::string, bool, std::vector<double>>;
using JsonObject = std::vector<std::pair<std::string, JsonValue>>;

// The object as JSON text, keys in the given order, one key per line.
std::string to_json(const JsonObject& obj);
// Writes to_json(obj) to path atomically (temporary file, then rename).
void write_json_atomically(const std::string& path, const JsonObject& obj);

}  // namespace dfmdem
