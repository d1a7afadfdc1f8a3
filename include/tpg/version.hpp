#pragma once

namespace tpg {
/// Version string recorded in every champion and checkpoint file ("0.1.0+<git describe>").
const char* code_version();
}  // namespace tpg
