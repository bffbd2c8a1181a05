// In the presets that route eigen_assert to a hook (host-debug, host-asan, host-nomalloc), the command
// line reports a failed Eigen assertion and aborts, as Eigen's default assert would.
#include <cstdio>
#include <cstdlib>

namespace irbnav::core {
void eigenAssertFailed(const char* expression, const char* file, int line) {
  std::fprintf(stderr, "irbnav: internal error: Eigen assertion '%s' failed at %s:%d\n", expression, file, line);
  std::abort();
}
}  // namespace irbnav::core
