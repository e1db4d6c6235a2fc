#pragma once
// The magnet resized to a stated aspect ratio xi = h_m / w_m [3.4] at the size the case states
// (geometry.magnet_aspect_ratio): plane strain keeps the area w h of the slice, axisymmetric
// (w the diameter) keeps the volume pi w^2 h / 4, so that a study over xi compares magnets of
// the same amount of material (thesis ch. 3).
namespace mushy {

struct MagnetSize {
  double width = 0.0;
  double height = 0.0;
};

// `width` x `height` (m) resized to height / width = `aspect_ratio`; the inputs must be positive.
MagnetSize magnet_at_aspect_ratio(double width, double height, double aspect_ratio,
                                  bool axisymmetric);

}  // namespace mushy
