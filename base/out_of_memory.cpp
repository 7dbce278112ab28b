#include "base/out_of_memory.hpp"

#include <cerrno>
#include <new>
#include <system_error>

#include "base/exit_codes.hpp"

namespace scara {

std::optional<std::string> out_of_memory(const std::exception& e, OutOfMemoryReader more) {
  if (dynamic_cast<const std::bad_alloc*>(&e)) return std::string("memory");
  if (const auto* s = dynamic_cast<const std::system_error*>(&e)) {
    if (s->code().value() == ENOMEM) return std::string(s->what());
    if (s->code().value() == EAGAIN) return std::string(s->what()) + ": no thread could be started";
  }
  return more ? more(e) : std::nullopt;
}

int run_guarded(std::string_view tool, std::ostream& err, const std::function<int()>& body, OutOfMemoryReader more) {
  try {
    return body();
  } catch (const std::exception& e) {
    if (auto what = out_of_memory(e, more)) {
      err << tool << ": out of memory (" << *what << "): the input is larger than this machine can handle\n";
      return kExitBadInput;
    }
    err << tool << ": internal error: " << e.what() << "\n";
  }
  return kExitInternal;
}

}  // namespace scara
