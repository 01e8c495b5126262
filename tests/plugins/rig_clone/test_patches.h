// Disk-like test patches built in code for the rig_clone geometry tests.
#pragma once

#include <cmath>
#include <random>

#include <Eigen/Core>

namespace rigcook::clone::testing {

struct Patch {
  Eigen::MatrixXd V;         // V by 3
  Eigen::MatrixXi F;         // F by 3, counter-clockwise seen from +z
  Eigen::VectorXi boundary;  // the outer ring, counter-clockwise
};

constexpr double kPi = 3.14159265358979323846;

// A planar unit disk: a centre vertex and rings k = 1..rings of 6k vertices at
// radius k / rings, consecutive rings zipped together by angle (6 rings^2
// triangles). Interior vertices are moved by up to jitter times the ring spacing
// in x and y (seeded, so deterministic); the boundary stays on the circle.
inline Patch MakeDisk(int rings, double jitter, unsigned seed = 7) {
  const int vertex_count = 1 + 3 * rings * (rings + 1);
  const auto ring_start = [](int k) { return k == 0 ? 0 : 1 + 3 * k * (k - 1); };
  const auto ring_size = [](int k) { return k == 0 ? 1 : 6 * k; };
  const double spacing = 1.0 / rings;
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> offset(-jitter * spacing, jitter * spacing);

  Patch patch;
  patch.V = Eigen::MatrixXd::Zero(vertex_count, 3);
  for (int k = 1; k <= rings; ++k) {
    for (int i = 0; i < ring_size(k); ++i) {
      const double angle = 2 * kPi * i / ring_size(k);
      patch.V.row(ring_start(k) + i) << k * spacing * std::cos(angle),
          k * spacing * std::sin(angle), 0;
      if (k < rings) {
        patch.V(ring_start(k) + i, 0) += offset(random);
        patch.V(ring_start(k) + i, 1) += offset(random);
      }
    }
  }
  patch.V(0, 0) += offset(random);
  patch.V(0, 1) += offset(random);

  patch.F.resize(6 * rings * rings, 3);
  int t = 0;
  for (int i = 0; i < 6; ++i) patch.F.row(t++) << 0, 1 + i, 1 + (i + 1) % 6;
  for (int k = 1; k < rings; ++k) {
    const int inner_count = ring_size(k), outer_count = ring_size(k + 1);
    const auto inner = [&](int i) { return ring_start(k) + i % inner_count; };
    const auto outer = [&](int o) { return ring_start(k + 1) + o % outer_count; };
    int i = 0, o = 0;
    while (i < inner_count || o < outer_count) {
      const double next_inner = static_cast<double>(i + 1) / inner_count;
      const double next_outer = static_cast<double>(o + 1) / outer_count;
      if (i == inner_count || (o < outer_count && next_outer <= next_inner)) {
        patch.F.row(t++) << inner(i), outer(o), outer(o + 1);
        ++o;
      } else {
        patch.F.row(t++) << inner(i), outer(o), inner(i + 1);
        ++i;
      }
    }
  }
  patch.boundary.resize(ring_size(rings));
  for (int i = 0; i < ring_size(rings); ++i) patch.boundary[i] = ring_start(rings) + i;
  return patch;
}

// Lifts a planar unit disk onto the unit upper hemisphere: radius r goes to
// polar angle r * pi / 2, so the boundary lands on the equator.
inline Eigen::MatrixXd LiftToHemisphere(const Eigen::MatrixXd& disk) {
  Eigen::MatrixXd lifted(disk.rows(), 3);
  for (Eigen::Index v = 0; v < disk.rows(); ++v) {
    const double radius = std::hypot(disk(v, 0), disk(v, 1));
    const double polar = radius * kPi / 2;
    const double scale = radius > 0 ? std::sin(polar) / radius : 0;
    lifted.row(v) << disk(v, 0) * scale, disk(v, 1) * scale, std::cos(polar);
  }
  return lifted;
}

// Lifts a planar disk onto the height field z = amplitude sin(3x) cos(2y).
inline Eigen::MatrixXd LiftToWaves(const Eigen::MatrixXd& disk, double amplitude) {
  Eigen::MatrixXd lifted = disk;
  for (Eigen::Index v = 0; v < disk.rows(); ++v) {
    lifted(v, 2) = amplitude * std::sin(3 * disk(v, 0)) * std::cos(2 * disk(v, 1));
  }
  return lifted;
}

}  // namespace rigcook::clone::testing
