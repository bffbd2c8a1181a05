#pragma once
// The self-test's check of the fix link on the target (fix_link_check.cpp): the portable HMAC-SHA256 against
// RFC 4231 and the serial fix link's verdicts, computed by the Cortex-M4's own code.

namespace irbnav::platform::cortex_m4f {

/// Prints one "ok" or "FAIL" line and returns whether it passed.
bool checkFixLinkOnTarget();

}  // namespace irbnav::platform::cortex_m4f
