#pragma once
/// @file
/// The process's standard streams as a command line tool should treat them: a write to a closed pipe is a
/// reported error (EPIPE), not a silent death by SIGPIPE, and standard output is flushed and checked before the
/// exit code is decided, so `irbnav eval > /dev/full` exits 1 with the reason.

#include <string>

namespace irbnav::platform::posix {

/// Ignores SIGPIPE for the whole process (call once, first): writes to a closed pipe or socket fail with EPIPE.
void ignoreBrokenPipe();
/// Flushes standard output; false with "standard output: <reason>" if it or an earlier write to it failed.
bool flushStandardOutput(std::string& error);

}  // namespace irbnav::platform::posix
