// Output paths stay inside the output folder: a config that tries
// to write elsewhere (an absolute path, a ".." component) is refused at
// validation, before anything is written.
#pragma once
#include <string>

namespace granfem::output {

// True when `p` is non-empty, relative, and no component is "..". [in] p: as in the config.
bool is_safe_relative_path(const std::string& p);

}  // namespace granfem::output
