#include "tpg/core/instruction.hpp"

#include <array>

namespace tpg {
namespace {
constexpr std::array<std::string_view, kOpCount> kOpNames{"add", "sub", "mul", "div", "neg_if_greater", "neg_if_less",
                                                          "neg", "cos", "log", "exp", "read",           "write"};
}

std::string_view op_name(Op op) {
  const auto i = static_cast<std::size_t>(op);
  return i < kOpNames.size() ? kOpNames[i] : std::string_view("?");
}

std::optional<Op> op_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kOpNames.size(); ++i)
    if (kOpNames[i] == name) return static_cast<Op>(i);
  return std::nullopt;
}

}  // namespace tpg
