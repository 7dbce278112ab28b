#pragma once
// Independent work items spread over the cores (internal). Each item writes only its own
// result slot, and the caller assembles them in index order: the output is the same whatever
// the thread count.
#include <cstddef>
#include <functional>

namespace scara::compiler::vision {

//! Calls work(i) once for every i < count, on up to cv::getNumThreads() threads (the calling
//! one among them; one when a batch compiles photos in parallel, cli/batch.cpp), and returns
//! when all are done. An exception thrown by an item is rethrown here (the lowest index's), the
//! other items run to their end.
void for_each_index(std::size_t count, const std::function<void(std::size_t)>& work);

}  // namespace scara::compiler::vision
