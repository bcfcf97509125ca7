// What the fuzz entries share: the scratch folder, writing an input to a
// file there, and the rule that only granfem's own errors are a refusal.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "frame/frame.hpp"
#include "render/render_error.hpp"
#include "solver/core/errors.hpp"

namespace granfem::fuzz {

// Writes the input to scratch_dir()/name; returns the path.
std::string write_input(const std::string& name, const std::uint8_t* data, std::size_t size);

// Runs f; returns the message of granfem's error when it throws one (a
// refusal: the input is named and what is wrong with it), "" when f returns.
// Any other exception aborts with its text: no input may end on a bare
// standard-library or third-party exception (say "vector::_M_fill_insert").
template <class F>
std::string refusal_of(F&& f) {
  try {
    f();
    return "";
  } catch (const Error& e) {
    return e.what();
  } catch (const frame::FrameError& e) {
    return e.what();
  } catch (const render::RenderError& e) {
    return e.what();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granfem fuzz: not a granfem error: %s\n", e.what());
    std::abort();
  }
}

}  // namespace granfem::fuzz
