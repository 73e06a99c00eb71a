// SPDX-License-Identifier: MIT
// The golden-vector suite: the same integer-only code drives every fixed-point function of
// shared/ over a deterministic stream of inputs on the host and on the Cortex-M4 under
// QEMU. Each function's inputs and outputs become a stream of 32-bit words; the host
// writes each stream's first words and the FNV-1a hash of all of it into a header
// (headkit_golden_gen), and the ARM image recomputes the streams and compares.
// Freestanding: no library headers beyond <stdint.h>.
#pragma once

#include <stdint.h>

#include "headkit/shared/encoder.hpp"
#include "headkit/shared/fixed_math.hpp"
#include "headkit/shared/head_fixed.hpp"

namespace headkit::golden {

inline constexpr int kKeptWords = 64;  // words of each stream kept verbatim in the header

// splitmix64: the same numbers on every target.
struct Random {
  uint64_t state;
  uint64_t next() {
    uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  int32_t in_range(int32_t lo, int32_t hi) {  // inclusive
    return static_cast<int32_t>(lo + static_cast<int64_t>(next() % (static_cast<uint64_t>(int64_t{hi} - lo) + 1)));
  }
};

struct Stream {
  const char* name;
  uint32_t cases = 0;
  uint32_t words = 0;
  uint64_t hash = 0xCBF29CE484222325ull;  // FNV-1a offset basis
  uint32_t first[kKeptWords] = {};

  void put(uint32_t w) {
    if (words < static_cast<uint32_t>(kKeptWords)) first[words] = w;
    ++words;
    for (int i = 0; i < 4; ++i) {
      hash ^= (w >> (8 * i)) & 0xFFu;
      hash *= 0x100000001B3ull;
    }
  }
  void put(int32_t w) { put(static_cast<uint32_t>(w)); }
};

inline constexpr int kStreams = 12;

// Fills `streams` (kStreams of them) with `cases` cases each.
inline void run_suite(Stream* streams, uint32_t cases) {
  using namespace fx;
  const HeadGeometry head = HeadGeometry::report();
  const Camera camera = Camera::report();
  const char* names[kStreams] = {"sincos",   "atan2",  "asin",    "isqrt",       "hypot",        "reciprocal",
                                 "cam_pose", "fixate", "project", "angle_pixel", "centre_pixel", "encoder"};
  for (int s = 0; s < kStreams; ++s) {
    streams[s] = Stream{};
    streams[s].name = names[s];
  }
  Random rng{20261213};
  auto point_mm = [&](int32_t lo_mm, int32_t hi_mm) {
    return Millimetres::from_raw(rng.in_range(lo_mm * 65536, hi_mm * 65536));
  };
  for (uint32_t i = 0; i < cases; ++i) {
    {
      Stream& st = streams[0];
      const Angle a{static_cast<uint32_t>(rng.next())};
      const SinCos sc = sincos(a);
      st.put(a.bam), st.put(sc.sin.raw), st.put(sc.cos.raw), ++st.cases;
    }
    {
      Stream& st = streams[1];
      const int32_t y = static_cast<int32_t>(rng.next()) >> rng.in_range(0, 30);
      const int32_t x = static_cast<int32_t>(rng.next()) >> rng.in_range(0, 30);
      st.put(y), st.put(x), st.put(atan2(y, x).bam), ++st.cases;
    }
    {
      Stream& st = streams[2];
      const Q30 s = Q30::from_raw(rng.in_range(-(1 << 30), 1 << 30));
      st.put(s.raw), st.put(asin(s).bam), ++st.cases;
    }
    {
      Stream& st = streams[3];
      const uint64_t v = rng.next() >> rng.in_range(0, 63);
      st.put(static_cast<uint32_t>(v)), st.put(static_cast<uint32_t>(v >> 32)), st.put(isqrt_floor(v));
      st.put(isqrt_round(v)), ++st.cases;
    }
    {
      Stream& st = streams[4];
      const Millimetres a = point_mm(-20000, 20000), b = point_mm(-20000, 20000);
      st.put(a.raw), st.put(b.raw), st.put(hypot(a, b).raw),
          st.put(sqrt(Millimetres::from_raw(a.raw & 0x7FFFFFFF)).raw);
      ++st.cases;
    }
    {
      Stream& st = streams[5];
      const Millimetres v = Millimetres::from_raw(rng.in_range(1, kInt32Max));
      st.put(v.raw), st.put(reciprocal<24, unit::Ratio>(v).raw), st.put(ratio(v, point_mm(1, 30000)).raw);
      ++st.cases;
    }
    {
      Stream& st = streams[6];
      const Angle alt{static_cast<uint32_t>(rng.next())}, az{static_cast<uint32_t>(rng.next())};
      const CamPose p = cam_pose(head, i % 2 ? Eye::left : Eye::right, alt, az);
      st.put(alt.bam), st.put(az.bam);
      for (const auto& row : p.rotation.m) {
        for (const Q30& v : row) st.put(v.raw);
      }
      st.put(p.centre.x.raw), st.put(p.centre.y.raw), st.put(p.centre.z.raw), ++st.cases;
    }
    {
      Stream& st = streams[7];
      const Vec3mm t{point_mm(-3000, 3000), point_mm(-3000, 3000), point_mm(-500, 5000)};
      HeadAngles a{};
      const Status status = fixate(head, t, a);
      st.put(t.x.raw), st.put(t.y.raw), st.put(t.z.raw), st.put(static_cast<uint32_t>(status));
      st.put(a.alt.bam), st.put(a.az_left.bam), st.put(a.az_right.bam), ++st.cases;
    }
    {
      Stream& st = streams[8];
      const Angle alt = Angle::from_bam(static_cast<uint32_t>(rng.in_range(-(1 << 29), 1 << 29)));
      const Angle az = Angle::from_bam(static_cast<uint32_t>(rng.in_range(-(1 << 29), 1 << 29)));
      const Vec3mm p{point_mm(-2000, 2000), point_mm(-2000, 2000), point_mm(-200, 5000)};
      Pixel px{};
      const Status status = project(head, camera, i % 2 ? Eye::left : Eye::right, alt, az, p, px);
      st.put(alt.bam), st.put(az.bam), st.put(p.x.raw), st.put(p.y.raw), st.put(p.z.raw);
      st.put(static_cast<uint32_t>(status)), st.put(px.x.raw), st.put(px.y.raw), ++st.cases;
    }
    {
      Stream& st = streams[9];
      const Angle a = Angle::from_bam(static_cast<uint32_t>(rng.in_range(-(1 << 28), 1 << 28)));
      const Pixels off = Pixels::from_raw(rng.in_range(-300 * 65536, 300 * 65536));
      st.put(a.bam), st.put(x_offset_of_angle(camera, a).raw), st.put(y_offset_of_angle(camera, a).raw);
      st.put(off.raw), st.put(angle_of_x_offset(camera, off).bam), st.put(angle_of_y_offset(camera, off).bam);
      ++st.cases;
    }
    {
      Stream& st = streams[10];
      const Angle alt = Angle::from_bam(static_cast<uint32_t>(rng.in_range(-(1 << 29), 1 << 29)));
      const Angle az = Angle::from_bam(static_cast<uint32_t>(rng.in_range(-(1 << 29), 1 << 29)));
      const Pixel px{Pixels::from_raw(rng.in_range(0, 511 * 65536)), Pixels::from_raw(rng.in_range(0, 511 * 65536))};
      Angle new_alt, new_az, d_alt, d_az;
      centre_pixel(camera, alt, az, px, new_alt, new_az);
      centring_step_small_angle(camera, px, d_alt, d_az);
      st.put(alt.bam), st.put(az.bam), st.put(px.x.raw), st.put(px.y.raw), st.put(new_alt.bam), st.put(new_az.bam);
      st.put(d_alt.bam), st.put(d_az.bam), ++st.cases;
    }
    {
      Stream& st = streams[11];
      const EncoderConfig e{2048, 66, 1, i % 2 ? 1 : -1, rng.in_range(-1000, 1000)};
      const int32_t counts = rng.in_range(-67000, 67000);
      const Angle a = angle_of_counts(e, counts);
      st.put(counts), st.put(a.bam), st.put(counts_of_angle(e, a)), ++st.cases;
    }
  }
}

}  // namespace headkit::golden
