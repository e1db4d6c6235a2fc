#pragma once
// liquid.flow as the contract sends it (issue 13, defect 2): what the drag acts relative to.
// The engines hold it as sent, for the echo, beside what it resolves to in their scene.
namespace mushy::dem {

enum class LiquidFlow {
  kAuto,    // the scene's: cavity in a capsule, cells in a billet with liquid cells, else at rest
  kCavity,  // the liquid moves with the capsule's cavity (liquid/cavity_flow.h)
  kAtRest,  // a liquid at rest, [2.6] / [4.25] / [5.5] / [6.5] as the thesis writes them
  kCells,   // the liquid moves with the liquid cells (liquid/cells/cell_liquid_velocity.h)
};

constexpr const char* liquid_flow_text(LiquidFlow f) {
  switch (f) {
    case LiquidFlow::kCavity:
      return "cavity";
    case LiquidFlow::kAtRest:
      return "at-rest";
    case LiquidFlow::kCells:
      return "cells";
    case LiquidFlow::kAuto:
      break;
  }
  return "auto";
}

// Resolved in a scene: whether the drag is relative to the cavity's liquid / the cells' liquid.
constexpr bool flow_follows_cavity(LiquidFlow f, bool capsule) {
  return f == LiquidFlow::kCavity || (f == LiquidFlow::kAuto && capsule);
}
constexpr bool flow_follows_cells(LiquidFlow f, bool capsule, bool cells) {
  return f == LiquidFlow::kCells || (f == LiquidFlow::kAuto && !capsule && cells);
}

}  // namespace mushy::dem
