#include "classic_common.hpp"

#include <stdexcept>

namespace tpg::classic_detail {

void check_params(const char* env_id, const std::map<std::string, double>& params,
                  std::initializer_list<const char*> accepted) {
  for (const auto& [name, value] : params) {
    bool known = false;
    for (const char* a : accepted) known = known || name == a;
    if (known) continue;
    std::string list;
    for (const char* a : accepted) list += (list.empty() ? "" : ", ") + std::string(a);
    throw std::invalid_argument(std::string(env_id) + ": unknown parameter '" + name +
                                "'; accepted parameters: " + (list.empty() ? "none" : list));
  }
}

}  // namespace tpg::classic_detail
