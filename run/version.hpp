#pragma once

namespace compacta {
const char* version();
}  // namespace compacta
