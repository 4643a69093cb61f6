#pragma once
// Kind: what a sphere is to the model (the vocabulary every layer shares).
#include <cstdint>

namespace dfmdem {

enum class Kind : std::uint8_t { Coarse = 0, Fine = 1, Boundary = 2 };

// "coarse", "fine", "boundary".
constexpr const char* kind_name(Kind k) {
  switch (k) {
    case Kind::Coarse:
      return "coarse";
    case Kind::Fine:
      return "fine";
    case Kind::Boundary:
      return "boundary";
  }
  return "?";
}

}  // namespace dfmdem
