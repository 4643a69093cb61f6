#include "core/container.hpp"

#include <numbers>

namespace dfmdem {

double ContainerGeometry::volume() const {
  if (shape == Shape::Box) return size.x * size.y * size.z;
  return std::numbers::pi * 0.25 * diameter * diameter * height;
}

Vec3 ContainerGeometry::lo() const {
  return shape == Shape::Box ? Vec3{0, 0, 0} : Vec3{-0.5 * diameter, -0.5 * diameter, 0};
}

Vec3 ContainerGeometry::hi() const {
  return shape == Shape::Box ? size : Vec3{0.5 * diameter, 0.5 * diameter, height};
}

}  // namespace dfmdem
