/* pty_modem_shim.c: an LD_PRELOAD library for the hil-emulated bench tests only (never linked into irbnav).
 * Debian 12's libserialport 0.1.1 refuses pseudo-terminals: sp_open() fails on TIOCMGET ("Inappropriate
 * ioctl for device") because a pty has no modem lines (docs/decisions/0005-bench-tests-on-pseudo-terminals.md). This wraps ioctl():
 * when a modem-line request (TIOCMGET, TIOCMSET, TIOCMBIS, TIOCMBIC) fails with ENOTTY, it succeeds, and
 * TIOCMGET reports DTR, RTS, CTS, DSR and CD raised. Every other ioctl passes through untouched.
 * Why this way: docs/decisions/0005-bench-tests-on-pseudo-terminals.md. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <stdarg.h>
#include <sys/ioctl.h>

int ioctl(int fd, unsigned long request, ...) {
  static int (*real_ioctl)(int, unsigned long, ...) = 0;
  if (real_ioctl == 0) real_ioctl = (int (*)(int, unsigned long, ...))dlsym(RTLD_NEXT, "ioctl");
  va_list ap;
  va_start(ap, request);
  void* arg = va_arg(ap, void*);
  va_end(ap);
  const int rc = real_ioctl(fd, request, arg);
  if (rc == -1 && errno == ENOTTY &&
      (request == TIOCMGET || request == TIOCMSET || request == TIOCMBIS || request == TIOCMBIC)) {
    if (request == TIOCMGET && arg != 0) *(int*)arg = TIOCM_DTR | TIOCM_RTS | TIOCM_CTS | TIOCM_DSR | TIOCM_CD;
    errno = 0;
    return 0;
  }
  return rc;
}
