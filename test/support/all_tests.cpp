// The one main of every CppUTest binary of irbnav.
//  - IEEE754ExceptionsPlugin: a test that raises divide-by-zero, overflow or invalid fails (NaN/Inf hunt).
//  - CPPUTEST_NO_LEAKCHECK=1 turns CppUTest's new/delete overloads off (for valgrind, toolchain.md §10).
#include <cstdlib>

#include "CppUTest/CommandLineTestRunner.h"
#include "CppUTest/MemoryLeakWarningPlugin.h"
#include "CppUTest/TestRegistry.h"
#include "CppUTestExt/IEEE754ExceptionsPlugin.h"

int main(int argc, char** argv) {
  if (std::getenv("CPPUTEST_NO_LEAKCHECK") != nullptr) MemoryLeakWarningPlugin::turnOffNewDeleteOverloads();
  IEEE754ExceptionsPlugin ieee754("IEEE754");
  TestRegistry::getCurrentRegistry()->installPlugin(&ieee754);
  return CommandLineTestRunner::RunAllTests(argc, argv);
}
