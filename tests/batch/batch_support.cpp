#include "batch_support.hpp"

#if defined(__SANITIZE_ADDRESS__)
// The fault injection sends SIGSEGV to a participant's process, which may still be this test's
// forked child before exec (crash_after_s: 0) and so still has AddressSanitizer's handler; that
// would report and abort (SIGABRT) instead of dying of the signal the test expects. Options in
// ASAN_OPTIONS still apply on top of this.
extern "C" const char* __asan_default_options() { return "handle_segv=0"; }
#endif

namespace {
const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new ersa::batch::testing::ScratchCleanup);
}
