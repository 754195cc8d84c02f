#include "batch_support.hpp"

namespace {
const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new ersa::batch::testing::ScratchCleanup);
}
