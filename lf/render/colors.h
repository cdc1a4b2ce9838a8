// lf/render/colors.h — the colours lf::render draws with (RGB), public so that tests and callers
// can find series, persons and highlights in the written images.
#pragma once

#include <cstddef>
#include <cstdint>

namespace lf::render {

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
};

/// Colour of plot series i (the matplotlib "tab10" cycle, repeating after 10).
Rgb series_color(size_t i);
/// Skeleton colour of person p (0 = person 1: blue, 1 = person 2: orange, then the tab10 cycle).
Rgb person_color(size_t p);
/// Frames flagged as interpenetrating: border, label (pure red; drawn nowhere else).
/// People a render draws at most (one tab10 colour each).
constexpr int64_t kMaxPersons = 10;
constexpr Rgb kCollisionColor{255, 0, 0};
/// Target trajectory in the top-down inset (green).
constexpr Rgb kTargetColor{44, 160, 44};
constexpr Rgb kZoneColor{190, 0, 190};  ///< keep-out zones (magenta: no person and no other mark has it)

}  // namespace lf::render
