#include "eigen_assert_hook.hpp"

#include "CppUTest/TestHarness.h"

namespace {
int g_capture_depth = 0;
int g_captured = 0;
const char* g_last_expression = "";
}  // namespace

#if defined(IRBNAV_EIGEN_ASSERT_HOOK)
namespace irbnav::core {
void eigenAssertFailed(const char* expression, const char* file, int line) {
  g_last_expression = expression;
  if (g_capture_depth > 0) {
    ++g_captured;
    return;
  }
  SimpleString text = StringFromFormat("eigen_assert failed: %s", expression);
  UtestShell::getCurrent()->fail(text.asCharString(), file, static_cast<size_t>(line));
}
}  // namespace irbnav::core
#endif

namespace irbnav::test {

EigenAssertCapture::EigenAssertCapture() {
  ++g_capture_depth;
  g_captured = 0;
}
EigenAssertCapture::~EigenAssertCapture() { --g_capture_depth; }
int EigenAssertCapture::failures() const { return g_captured; }
const char* EigenAssertCapture::lastExpression() const { return g_last_expression; }

bool eigenAssertHookActive() {
#if defined(IRBNAV_EIGEN_ASSERT_HOOK)
  return true;
#else
  return false;
#endif
}

}  // namespace irbnav::test
