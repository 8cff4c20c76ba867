// Vessel classes by their Orbiter class name, as scenario files name them.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "world/vessels/vessel.hpp"

namespace drm1 {

/// A new vessel of `class_name` with its class caps set, or nullptr for an unknown class.
std::unique_ptr<Vessel> create_vessel(std::string_view class_name, std::string name);
std::vector<std::string_view> registered_classes();

}  // namespace drm1
