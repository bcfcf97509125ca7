// The fuzz targets' entry points, one per reader (tests/fuzz/README.md). Each
// takes one input as bytes, feeds it through what granfem does with such a
// file, and returns "" when granfem accepts it, or the message of granfem's
// own error (granfem::Error, frame::FrameError, render::RenderError: naming
// the file or the JSON pointer) when it refuses it. Anything else -- a bare standard-library exception, a
// crash, a sanitizer report, a hang -- is a finding. The libFuzzer mains
// (fuzz_main_*.cpp, clang only) and the regression test
// (test_fuzz_regressions.cpp, every build) call the same functions.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

namespace granfem::fuzz {

// A config file's text through prepare_runs (extends, sweep, typing,
// validation with the run limits) and on, for each run small enough to be
// cheap, through the scene builder, the solver's set-up (masses, stable
// step) and the plan: what `granfem run` does before its first step.
std::string config_input(const std::uint8_t* data, std::size_t size);
// A frame file through frame::read_frame and, for a frame that reads, the
// renderer's frame checks and geometry (points, cells, area, field range,
// force chains) and the VTU writer.
std::string frame_input(const std::uint8_t* data, std::size_t size);
// A checkpoint file through read_checkpoint_header and restore_checkpoint
// (solver and pipeline state) into the run of tests/fuzz/checkpoint_config.json.
std::string checkpoint_input(const std::uint8_t* data, std::size_t size);
// An outline file (outline_file of tests/fuzz/outline_config.json) through
// the config reader, validation (meshing every grain kind) and the scene.
std::string outline_input(const std::uint8_t* data, std::size_t size);

// A private scratch folder for this process (files the entries write).
std::string scratch_dir();

}  // namespace granfem::fuzz
