// Cache keys: solver results are kept under a key = hash of the
// solver-relevant config and granfem's version, so that re-rendering with a
// new colour map does not re-solve; the render key adds what only changes
// images. Both are FNV-1a 64-bit hashes of canonical JSON text (nlohmann's
// objects are key-sorted, so the text is canonical).
//
// Solver-relevant: everything except /render, /description, /display_units,
// /solver/threads (results are bitwise reproducible at a thread count, and
// a different count changes no physics), /outputs/plots and, inside
// /outputs, the keys that only name or encode images (file, fps, crf, folder
// of fringes/force_chains). --steps enters the key: a smoke run is not a run.
#pragma once
#include <string>

#include <nlohmann/json.hpp>

#include "solver/core/types.hpp"

namespace granfem::run {

std::string solver_key(const nlohmann::json& doc, Step max_steps);
std::string render_key(const nlohmann::json& doc, const std::string& solver_key);
// FNV-1a 64 of the text, as 16 hex digits.
std::string fnv1a_hex(const std::string& text);

}  // namespace granfem::run
