// Reading a JSON file that may be missing or damaged (a task's result, last
// night's report): a value to test, never an exception.
#pragma once
#include <filesystem>

#include <nlohmann/json.hpp>

namespace granfem::output {

// The file's JSON, or null when it is missing or does not parse.
nlohmann::json read_json_or_null(const std::filesystem::path& path);

}  // namespace granfem::output
