#pragma once
// Out of memory is bad input (exit 3, "the input is larger than this machine can handle"), never a
// crash or an internal error: what every tool's main and every worker thread catch.
#include <exception>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>

namespace scara {

//! Recognises another library's out-of-memory exception (OpenCV's, in the compiler's tools).
using OutOfMemoryReader = std::optional<std::string> (*)(const std::exception&);

//! What ran out, when e means the machine ran out of memory or threads: std::bad_alloc, or a
//! std::system_error of ENOMEM or EAGAIN (std::thread's when no thread can be made); with
//! `more`, also what it recognises. Nothing for any other exception.
std::optional<std::string> out_of_memory(const std::exception& e, OutOfMemoryReader more = nullptr);

//! A tool's main: runs body; out of memory is 3 with "TOOL: out of memory (...): ..." on err,
//! any other exception 70 with its text (a bug).
int run_guarded(std::string_view tool, std::ostream& err, const std::function<int()>& body, OutOfMemoryReader more = nullptr);

}  // namespace scara
