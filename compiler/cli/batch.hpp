#pragma once
// scara-cc batch mode: several photos compiled on several threads. Each photo is an independent
// compile_photo() call on shared read-only settings, so the bytes are those of a single compile.
#include <string>
#include <vector>

#include "compiler/cli/compile_job.hpp"

namespace scara::compiler::cli {

//! One outcome per photo, in the photos' order. jobs = 0 uses every hardware thread.
std::vector<CompileOutcome> compile_all(const std::vector<std::string>& photo_paths, const CompileSettings& settings,
                                        unsigned jobs);

}  // namespace scara::compiler::cli
