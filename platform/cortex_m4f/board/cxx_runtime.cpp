// The few C++ runtime hooks a -fno-exceptions, -fno-rtti, heap-free image needs, defined here so that
// libsupc++'s versions (which reach std::terminate, abort and the heap) are never linked.
extern "C" {
// Called if a pure virtual function is ever invoked (a bug): stop here, visibly, in a debugger.
void __cxa_pure_virtual() {
  for (;;) {
  }
}
// Static objects are never destroyed on a board that never exits: registering their destructors would
// pull in a table (and, in newlib, a heap-backed one), so registration is a no-op.
int __cxa_atexit(void (*)(void*), void*, void*) { return 0; }
void* __dso_handle = nullptr;
}
