#include "synth/frame_renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "drive/annotation_store.h"
#include "synth/synth_random.h"

namespace digihead {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr int kNoiseBits = 18;
constexpr double kAmbient = 0.42, kSunLight = 0.78;

inline float coverage(double halfWidth, double dist, double footprint) {
  // Fraction of a pixel of size `footprint` covered by a line of half-width `halfWidth`
  // whose centre is `dist` away: cheap anti-aliasing of road markings.
  const double inside = halfWidth - std::abs(dist), f = std::max(footprint, 1e-4);
  // More than a footprint away the quotient is beyond ±1 whatever its rounding,
  // so the clamped value is known without dividing (most pixels are far from paint).
  if (inside < -f) return 0.f;
  if (inside > f) return 1.f;
  return static_cast<float>(std::clamp(inside / f + 0.5, 0.0, 1.0));
}

// The pixels [xs, xe] of a panel's row that can be drawn. `monotone`: a, b
// and the ray parameter are monotone along it (the denominator keeps its
// sign), so block-wise depth bounds are valid too.
struct RowRange { int xs, xe; bool monotone; };

// A row of a panel's screen box runs x = x0 … x1 with a = na/den, b = nb/den,
// each of na, nb, den growing by dA, dB, dDen a pixel. Where den keeps its
// sign, a and b are monotone, so the row's a-range where the outline can be
// solid (PanelOutline::coverableSpan over its b-range) is one x-interval, found in
// closed form and widened by two pixels. False: nothing in the row is drawn.
bool drawableRowRange(const PanelOutline& outline, double den, double na, double nb, double dDen, double dA, double dB,
                      int x0, int x1, RowRange& r) {
  r = {x0, x1, false};
  const int steps = x1 - x0;
  const double den1 = den + steps * dDen;
  if (!(std::min(std::abs(den), std::abs(den1)) > 1e-9) || (den > 0) != (den1 > 0)) return true;  // edge-on: test each pixel
  const double aFirst = na / den, aLast = (na + steps * dA) / den1, b0 = nb / den, b1 = (nb + steps * dB) / den1;
  const double aMin = std::min(aFirst, aLast), aMax = std::max(aFirst, aLast), bMin = std::min(b0, b1), bMax = std::max(b0, b1);
  if (!std::isfinite(aMin) || !std::isfinite(aMax) || !std::isfinite(bMin) || !std::isfinite(bMax)) return true;
  if (bMax < -1e-7 || bMin > 1 + 1e-7) return false;
  double aLo, aHi;
  if (!outline.coverableSpan(std::max(0.0, bMin - 1e-7), std::min(1.0, bMax + 1e-7), aLo, aHi)) return false;
  if (aMax < aLo - 1e-7 || aMin > aHi + 1e-7) return false;
  if (aMax - aMin > 1e-6) {
    // a enters [aLo, aHi] at one crossing and leaves at the other.
    const bool rising = aLast > aFirst;
    const double aIn = rising ? aLo : aHi, aOut = rising ? aHi : aLo;
    auto crossing = [&](double av) { return (av * den - na) / (dA - av * dDen); };
    if (rising ? aFirst < aIn : aFirst > aIn) {
      const double k = crossing(aIn);
      if (std::isfinite(k)) r.xs = x0 + std::clamp(static_cast<int>(std::floor(k)) - 2, 0, steps);
    }
    if (rising ? aLast > aOut : aLast < aOut) {
      const double k = crossing(aOut);
      if (std::isfinite(k)) r.xe = x0 + std::clamp(static_cast<int>(std::ceil(k)) + 2, 0, steps);
    }
  }
  r.monotone = true;
  return true;
}

inline void mix(float* c, const float* m, float t) {
  for (int k = 0; k < 3; ++k) c[k] += (m[k] - c[k]) * t;
}

// A uniform number in [0, 1) for integer cell (i, j) of a purpose.
inline double cellUnit(std::uint64_t seed, std::uint64_t purpose, long long i, long long j, int which = 0) {
  const std::uint64_t h = hashSeed(seed, purpose, (static_cast<std::uint64_t>(i) << 32) ^ static_cast<std::uint32_t>(j));
  return static_cast<double>(mixBits(h + static_cast<std::uint64_t>(which)) >> 11) * 0x1.0p-53;
}

// Suburb road surface: repair patches (fresh black asphalt or grey concrete)
// in 6 m cells and manhole covers on a 15 m lattice, fixed in the world.
inline float suburbSurfaceTone(std::uint64_t seed, double X, double Y) {
  float tone = 1.f;
  const double cx = X / 6, cy = Y / 6;
  const long long i = static_cast<long long>(std::floor(cx)), j = static_cast<long long>(std::floor(cy));
  if (cellUnit(seed, 0x9A7C, i, j) < 0.2) {
    const double fx = cx - static_cast<double>(i), fy = cy - static_cast<double>(j);
    const double x0 = 0.5 * cellUnit(seed, 0x9A7C, i, j, 1), x1 = x0 + 0.2 + 0.5 * cellUnit(seed, 0x9A7C, i, j, 2);
    const double y0 = 0.5 * cellUnit(seed, 0x9A7C, i, j, 3), y1 = y0 + 0.2 + 0.5 * cellUnit(seed, 0x9A7C, i, j, 4);
    if (fx > x0 && fx < x1 && fy > y0 && fy < y1) tone = cellUnit(seed, 0x9A7C, i, j, 5) < 0.55 ? 0.62f : 1.55f;
  }
  const double mx = X / 15, my = Y / 15;
  const long long mi = static_cast<long long>(std::floor(mx)), mj = static_cast<long long>(std::floor(my));
  if (cellUnit(seed, 0x3A4, mi, mj) < 0.45) {
    const double ox = 15 * (static_cast<double>(mi) + 0.15 + 0.7 * cellUnit(seed, 0x3A4, mi, mj, 1));
    const double oy = 15 * (static_cast<double>(mj) + 0.15 + 0.7 * cellUnit(seed, 0x3A4, mi, mj, 2));
    const double r = std::hypot(X - ox, Y - oy);
    if (r < 0.34) tone = r > 0.29 ? 0.45f : 0.8f + 0.3f * static_cast<float>(std::fmod(std::abs(X - ox) * 20, 1.0) < 0.5);
  }
  return tone;
}

const float kHaze[3] = {0.86f, 0.80f, 0.74f};
// Ambient and sun strength of the suburb's conditions (the other styles: the constants).
inline void lightOf(SynthConditions c, double& ambient, double& sun) {
  if (c == SynthConditions::Dusk) { ambient = 0.45 * kAmbient; sun = 1.2 * kSunLight; }
  else if (c == SynthConditions::Wet) { ambient = 1.15 * kAmbient; sun = 0.3 * kSunLight; }
}

const float kWhitePaint[3] = {0.80f, 0.82f, 0.82f};
const float kYellowPaint[3] = {0.10f, 0.52f, 0.72f};

}  // namespace

void FrameRenderer::ownLaneWindow(double s, bool reverse, double& sMin, double& sMax) {
  if (reverse) { sMin = s - kOwnLaneLookAhead; sMax = s + 5; }
  else { sMin = s - 5; sMax = s + kOwnLaneLookAhead; }
}

FrameRenderer::FrameRenderer(const SynthWorld& world, const CameraIntrinsics& k, bool reverse, bool testEveryPanelPixel)
    : m_world(world), m_k(k), m_reverse(reverse), m_testEveryPanelPixel(testEveryPanelPixel) {
  const cv::Size size = k.size;
  m_radiance.create(size, CV_32FC3);
  m_depth.create(size, CV_32FC1);
  m_panelDepth.create(size, CV_64FC1);
  m_labels.create(size, CV_8UC1);
  m_blocksPerRow = (size.width + kDepthBlock - 1) / kDepthBlock;
  m_blockMaxDepth.assign(static_cast<std::size_t>(m_blocksPerRow) * size.height, kInf);
  SynthRandom r(0x5E75, 1);
  m_noise.resize(std::size_t(1) << kNoiseBits);
  for (float& v : m_noise) v = static_cast<float>(r.normal());
  m_noise2.resize(m_noise.size());
  for (float& v : m_noise2) v = static_cast<float>(r.normal());
  m_fixedPattern.resize(static_cast<std::size_t>(size.area()) * 3);
  for (float& v : m_fixedPattern) v = static_cast<float>(r.normal());
  m_vignette.resize(static_cast<std::size_t>(size.area()));
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const double rx = (x - k.cx) / k.fx, ry = (y - k.cy) / k.fy;
      const double c2 = 1.0 / (1 + rx * rx + ry * ry);
      m_vignette[static_cast<std::size_t>(y) * size.width + x] = static_cast<float>(0.55 + 0.45 * c2 * c2);
    }
}

void FrameRenderer::renderShadows(const VehicleFrame& f) {
  // Each ground shadow's outline, clipped to the space in front of the camera
  // and projected, filled into a mask; a small blur is the penumbra. Shadows
  // only change light: the labels never see them.
  const int W = m_k.size.width, H = m_k.size.height;
  const bool wet = m_world.conditions() == SynthConditions::Wet;
  cv::Mat mask(H, W, CV_8UC1, cv::Scalar(0));
  const Eigen::Vector3d C = f.camera.position;
  const Eigen::Matrix3d Rt = f.camera.rotation.transpose();
  constexpr int kShift = 4;  // sub-pixel bits of cv::fillPoly
  constexpr double kNear = 0.3;
  std::vector<Eigen::Vector3d> cam, clipped;
  std::vector<cv::Point> pts;
  for (const bool foliage : {true, false})  // buildings' full shadow over the trees' partial one
    for (const GroundShadow& g : m_world.shadows()) {
      if (g.foliage != foliage) continue;
      if ((g.centre - Eigen::Vector2d(C.x(), C.y())).norm() - g.radius > 160) continue;
      cam.clear();
      for (const auto& q : g.outline) cam.push_back(Rt * (Eigen::Vector3d(q.x(), q.y(), 0) - C));
      // Clip to the near plane and to a frustum one frame-width wider on each side (no vertex then
      // projects far off the image, and nothing is clamped).
      const double fx = m_k.fx, fy = m_k.fy, cx = m_k.cx, cy = m_k.cy;
      const Eigen::Vector3d planes[5] = {{0, 0, 1}, {fx, 0, cx + W}, {-fx, 0, 2.0 * W - cx}, {0, fy, cy + H}, {0, -fy, 2.0 * H - cy}};
      const double offsets[5] = {-kNear, 0, 0, 0, 0};
      for (int pl = 0; pl < 5 && cam.size() >= 3; ++pl) {
        clipped.clear();
        for (std::size_t k = 0; k < cam.size(); ++k) {
          const Eigen::Vector3d& a = cam[k];
          const Eigen::Vector3d& b = cam[(k + 1) % cam.size()];
          const double da = planes[pl].dot(a) + offsets[pl], db = planes[pl].dot(b) + offsets[pl];
          if (da >= 0) clipped.push_back(a);
          if ((da >= 0) != (db >= 0)) clipped.push_back(a + (b - a) * (da / (da - db)));
        }
        cam.swap(clipped);
      }
      if (cam.size() < 3) continue;
      pts.clear();
      for (const auto& q : cam) {
        const double u = cx + fx * q.x() / q.z(), v = cy + fy * q.y() / q.z();
        pts.emplace_back(static_cast<int>(std::lround(u * (1 << kShift))), static_cast<int>(std::lround(v * (1 << kShift))));
      }
      cv::fillPoly(mask, std::vector<std::vector<cv::Point>>{pts}, cv::Scalar(foliage ? 210 : 255), cv::LINE_8, kShift);
    }
  mask.convertTo(m_shadow, CV_32F, 1.0 / 255);
  cv::GaussianBlur(m_shadow, m_shadow, wet ? cv::Size(15, 15) : cv::Size(5, 5), 0);
}

void FrameRenderer::renderSky(const VehicleFrame& f) {
  const int W = m_k.size.width, H = m_k.size.height;
  const TextureBank& tex = m_world.textures();
  const bool mountain = m_world.style() == SynthStyle::Mountain;
  const double yaw0 = f.camera.yaw();
  // Azimuth/elevation on a coarse grid, interpolated: the mapping is smooth.
  const int step = 8;
  const int gw = (W + step - 1) / step + 1, gh = (H + step - 1) / step + 1;
  std::vector<float> az(static_cast<std::size_t>(gw) * gh), el(az.size());
  for (int gy = 0; gy < gh; ++gy)
    for (int gx = 0; gx < gw; ++gx) {
      const Eigen::Vector3d d = (m_r0 + gx * step * m_ru + gy * step * m_rv).normalized();
      az[static_cast<std::size_t>(gy) * gw + gx] = static_cast<float>(std::remainder(std::atan2(d.y(), d.x()) - yaw0, 2 * M_PI));
      el[static_cast<std::size_t>(gy) * gw + gx] = static_cast<float>(std::asin(std::clamp(d.z(), -1.0, 1.0)));
    }
  const float zenith[3] = {0.80f, 0.50f, 0.26f};
  const float farCol[3][3] = {{0.78f, 0.70f, 0.64f}, {0.52f, 0.52f, 0.46f}, {0.16f, 0.24f, 0.17f}};
  const float cityCol[3][3] = {{0.74f, 0.70f, 0.66f}, {0.62f, 0.60f, 0.58f}, {0.52f, 0.52f, 0.52f}};
  for (int y = 0; y < H; ++y) {
    float* rad = m_radiance.ptr<float>(y);
    float* dep = m_depth.ptr<float>(y);
    unsigned char* lab = m_labels.ptr<unsigned char>(y);
    const int gy = y / step;
    const float ty = static_cast<float>(y - gy * step) / step;
    for (int x = 0; x < W; ++x) {
      if (dep[x] != kInf) continue;  // ground or an object is in front
      const int gx = x / step;
      const float tx = static_cast<float>(x - gx * step) / step;
      const std::size_t i00 = static_cast<std::size_t>(gy) * gw + gx;
      const float a = (az[i00] * (1 - tx) + az[i00 + 1] * tx) * (1 - ty) + (az[i00 + gw] * (1 - tx) + az[i00 + gw + 1] * tx) * ty;
      const float e = (el[i00] * (1 - tx) + el[i00 + 1] * tx) * (1 - ty) + (el[i00 + gw] * (1 - tx) + el[i00 + gw + 1] * tx) * ty;
      float* c = rad + 3 * x;
      lab[x] = kUnsafe;
      const float h = std::clamp(e / 0.7f, 0.f, 1.f);
      for (int k = 0; k < 3; ++k) c[k] = kHaze[k] + (zenith[k] - kHaze[k]) * std::sqrt(h);
      const double worldAz = yaw0 + a;
      if (e > 0) {
        float cl;
        tex.clouds.sample(worldAz / tex.clouds.texel(), (0.6 / (e + 0.12)) / tex.clouds.texel() * 0.25, 1, &cl);
        const float cloud = cl * std::clamp(e * 6.f, 0.f, 1.f);
        const float cc[3] = {1.05f - 0.25f * cl, 1.05f - 0.25f * cl, 1.08f - 0.25f * cl};
        mix(c, cc, cloud * 0.9f);
      }
      double tops[SynthWorld::kFarLayers];
      m_world.farLayerElevations(worldAz, tops);
      for (int l = 0; l < SynthWorld::kFarLayers; ++l) {
        const double top = tops[l];
        if (e < top) {
          const float* col = mountain ? farCol[l] : cityCol[l];
          float shadeV = 1;
          if (mountain && l == 2) {
            float fo[4];
            tex.foliage.sample(worldAz * 3000 / 1.0, e * 3000, 3, fo);  // RGB
            shadeV = 0.6f + 6.f * fo[1];
          } else if (mountain) {
            float st;
            tex.stains.sample(worldAz * 900, e * 900, 1, &st);
            shadeV = 0.85f + 0.4f * (st - 1);
          } else {
            const double wx = std::fmod(std::abs(worldAz) * 2500, 4.0), wy = std::fmod(e * 2500, 3.5);
            shadeV = (wx < 2.2 && wy < 1.8) ? 0.82f : 1.0f;
          }
          for (int k = 0; k < 3; ++k) c[k] = col[k] * shadeV;
        }
      }
    }
  }
}

void FrameRenderer::renderGround(const VehicleFrame& f) {
  const int W = m_k.size.width, H = m_k.size.height;
  const SynthWorld& w = m_world;
  const TextureBank& tex = w.textures();
  const RoadProfile& road = w.road();
  const bool city = isStreetGrid(w.style());
  const bool suburb = w.style() == SynthStyle::Suburb;
  const bool wet = w.conditions() == SynthConditions::Wet;
  const std::uint64_t worldSeed = w.seed();
  double ambient = kAmbient, sunLight = kSunLight;
  lightOf(w.conditions(), ambient, sunLight);
  const Eigen::Vector3d C = f.camera.position;
  const double sunUp = std::max(0.05, w.sun().z());
  const double motion = f.speed * f.exposureTime;  // metres the ground moves during the exposure
  double labMin, labMax;
  ownLaneWindow(f.s, m_reverse, labMin, labMax);
  const double surfMin = f.s - 450, surfMax = f.s + 450;
  double laneLo, laneHi;
  road.ownLane(m_reverse, laneLo, laneHi);
  // The suburb's own lane runs to the kerb: its parking strip is safe where nothing stands.
  if (suburb) (m_reverse ? laneHi : laneLo) += (m_reverse ? 1 : -1) * road.parkingWidth;
  const double qMin = city ? labMin : surfMin, qMax = city ? labMax : surfMax;
  const double maxD = suburb ? road.halfAsphalt() + 0.5 : city ? road.travelHalfWidth() + 0.5 : w.routeIndex().reach() - 1;
  const CityGrid& g = w.grid();
  const double B = g.pitch, ha = road.halfAsphalt(), sw = g.sidewalk, rc = g.cornerRadius;
  const double th = road.travelHalfWidth();
  const int step = 8;
  std::vector<double> sampS(static_cast<std::size_t>(W / step + 2)), sampD(sampS.size());
  std::vector<char> sampOk(sampS.size()), spanOk(sampS.size());
  std::vector<double> sampX(sampS.size()), sampY(sampS.size());
  const double hazeDist = city ? 700 : 1100;

  for (int y = 0; y < H; ++y) {
    const Eigen::Vector3d rowDir = m_r0 + y * m_rv;
    if ((rowDir + 0 * m_ru).z() >= -1e-6 && (rowDir + (W - 1) * m_ru).z() >= -1e-6) continue;
    // Exact route coordinates at sample columns.
    const int ns = (W - 1) / step + 1;
    for (int i = 0; i <= ns; ++i) {
      const int x = std::min(i * step, W - 1);
      const Eigen::Vector3d d = rowDir + x * m_ru;
      sampOk[static_cast<std::size_t>(i)] = 0;
      if (d.z() >= -1e-6) continue;
      const double lambda = -C.z() / d.z();
      sampX[static_cast<std::size_t>(i)] = C.x() + lambda * d.x();
      sampY[static_cast<std::size_t>(i)] = C.y() + lambda * d.y();
      RouteCoordinates rcd;
      if (lambda < 1500 && w.routeIndex().locate(sampX[static_cast<std::size_t>(i)], sampY[static_cast<std::size_t>(i)], qMin, qMax, maxD, rcd)) {
        sampOk[static_cast<std::size_t>(i)] = 1;
        sampS[static_cast<std::size_t>(i)] = rcd.s;
        sampD[static_cast<std::size_t>(i)] = rcd.d;
      }
    }
    for (int i = 0; i < ns; ++i) {
      const std::size_t a = static_cast<std::size_t>(i), b = a + 1;
      spanOk[a] = sampOk[a] && sampOk[b] &&
                  std::abs(sampS[b] - sampS[a]) < 1.5 * std::hypot(sampX[b] - sampX[a], sampY[b] - sampY[a]) + 0.3;
    }
    float* rad = m_radiance.ptr<float>(y);
    float* dep = m_depth.ptr<float>(y);
    const double* panelDep = m_panelDepth.ptr<double>(y);
    unsigned char* lab = m_labels.ptr<unsigned char>(y);
    for (int x = 0; x < W; ++x) {
      const Eigen::Vector3d d = rowDir + x * m_ru;
      if (d.z() >= -1e-6) continue;
      const double lambda = -C.z() / d.z();
      // Hidden behind a panel: exactly the test a panel drawn after the ground would fail.
      if (panelDep[x] < static_cast<double>(static_cast<float>(lambda))) continue;
      const double X = C.x() + lambda * d.x(), Y = C.y() + lambda * d.y();
      const double dist = lambda * d.norm();
      // Route coordinates: interpolated between exact samples where that is safe.
      const int i = x / step;
      const int xa = i * step, xb = std::min((i + 1) * step, W - 1);
      bool ok = false;
      double s = 0, dd = 0;
      const std::size_t ia = static_cast<std::size_t>(i), ib = ia + 1;
      if (x == xa && sampOk[ia]) { ok = true; s = sampS[ia]; dd = sampD[ia]; }
      else if (spanOk[ia]) {
        const double t = static_cast<double>(x - xa) / (xb - xa);
        ok = true;
        s = sampS[ia] + (sampS[ib] - sampS[ia]) * t;
        dd = sampD[ia] + (sampD[ib] - sampD[ia]) * t;
      } else if ((sampOk[ia] || sampOk[ib]) && dist < 1500) {
        RouteCoordinates rcd;
        if (w.routeIndex().locate(X, Y, qMin, qMax, maxD, rcd)) { ok = true; s = rcd.s; dd = rcd.d; }
      }
      const double fp = dist / m_k.fx;                                   // across the view (m/pixel)
      const double fpd = fp * d.norm() / std::max(0.02, -d.z());          // along the view (grazing)
      const double foot = std::sqrt(fp * std::max(fpd, motion));
      float c[3];
      unsigned char label = kUnsafe;
      const double shade = city ? 0.0 : (ok ? w.shade(s) : f.shade);
      float st;
      tex.stains.sample(X / tex.stains.texel(), Y / tex.stains.texel(), tex.stains.levelFor(foot), &st);
      bool asphalt = false;
      float paint = 0;
      const float* paintCol = kWhitePaint;
      if (city) {
        const double ux = X - B * std::round(X / B), vy = Y - B * std::round(Y / B);
        const double ax = std::abs(ux), ay = std::abs(vy);
        const bool inNs = ax <= ha, ew = ay <= ha;
        double lat = 0, along = 0, alongW = 0;
        bool street = false, cornerFill = false, sidewalk = false, curb = false;
        if (inNs && ew) { asphalt = true; }
        else if (inNs || ew) {
          asphalt = true; street = true;
          lat = inNs ? ux : vy; along = inNs ? vy : ux; alongW = inNs ? Y : X;
          if (std::abs(along) < ha + rc) street = false;
        } else if (ax < ha + rc && ay < ha + rc) {
          const double r = std::hypot(ax - (ha + rc), ay - (ha + rc));
          if (r > rc) { asphalt = true; cornerFill = true; }
          else if (r > rc - 0.2) curb = true;
          else sidewalk = true;
        } else if (ax <= ha + 0.2 || ay <= ha + 0.2) curb = true;
        else if (ax <= ha + sw || ay <= ha + sw) sidewalk = true;
        (void)cornerFill;
        if (asphalt) {
          float a;
          tex.asphalt.sample(X / tex.asphalt.texel(), Y / tex.asphalt.texel(), tex.asphalt.levelFor(foot), &a);
          float v = 0.20f * a * st;
          if (suburb) v *= suburbSurfaceTone(worldSeed, X, Y) * (wet ? 0.55f : 1.f);
          c[0] = v * 1.02f; c[1] = v; c[2] = v * 0.98f;
          if (street) {
            const double al = std::abs(lat), aa = std::abs(along);
            if (suburb && al < ha - 0.4) {
              // A zebra crossing in the middle of half the suburb's street segments.
              const long long si = static_cast<long long>(std::round(X / B)), sj = static_cast<long long>(std::round(Y / B));
              const long long sk = inNs ? si * 2 : sj * 2 + 1;
              const long long sa = static_cast<long long>(std::floor((alongW + 0.5 * B) / B));
              if (cellUnit(worldSeed, 0x2EB7A, sk, sa) < 0.5) {
                const double a0 = (ha + rc + 8 + 22 * cellUnit(worldSeed, 0x2EB7A, sk, sa, 1)) * (cellUnit(worldSeed, 0x2EB7A, sk, sa, 2) < 0.5 ? -1 : 1);
                const float zebra = coverage(0.25, std::fmod(al + 100.0, 1.0) - 0.5, fp) * coverage(1.5, along - a0, fpd);
                if (zebra > paint) { paint = zebra; paintCol = kWhitePaint; }
              }
            }
            paint = std::max(paint, coverage(0.05, al - 0.14, fp));
            if (paint > 0) paintCol = kYellowPaint;
            // The dash pattern only matters on the lane line (0 · anything = 0). The suburb's
            // kerbside strip is unmarked.
            const float laneLine = suburb ? 0.f : coverage(0.06, al - road.laneWidth, fp);
            const float lane = laneLine == 0.f ? 0.f : laneLine * coverage(1.5, std::fmod(std::abs(alongW), 9.0) - 1.5, fpd);
            const float park = suburb ? 0.f : coverage(0.06, al - th, fp);
            float cross = 0;
            if (aa > ha + rc + 1 && aa < ha + rc + 4 && al < ha - 0.4)
              cross = coverage(0.25, std::fmod(al + 100.0, 1.0) - 0.5, fp) * coverage(1.5, aa - (ha + rc + 2.5), fpd);
            const float stopLine = (lat * along < 0 && al < th) ? coverage(0.2, aa - (ha + rc + 4.6), fpd) : 0.f;
            const float white = std::max({lane, park, cross, stopLine});
            if (white > paint) { paint = white; paintCol = kWhitePaint; }
          }
        } else if (curb || sidewalk) {
          float a;
          tex.wall.sample(X / tex.wall.texel(), Y / tex.wall.texel(), tex.wall.levelFor(foot), &a);
          const double jx = std::fmod(std::abs(X), 1.5), jy = std::fmod(std::abs(Y), 1.5);
          const float joint = curb ? 0.f : std::max(coverage(0.01, jx - 0.75, fp), coverage(0.01, jy - 0.75, fp));
          const float v = (curb ? 0.55f : 0.42f) * a * (0.9f + 0.1f * st) * (1 - 0.45f * joint) * (wet ? 0.7f : 1.f);
          c[0] = v * 0.95f; c[1] = v; c[2] = v * 1.03f;
        } else {
          float gcol[3];
          tex.grass.sample(X / tex.grass.texel(), Y / tex.grass.texel(), tex.grass.levelFor(foot), gcol);
          for (int k = 0; k < 3; ++k) c[k] = gcol[k] * 1.2f * st;
        }
      } else {
        const double ad = ok ? std::abs(dd) : 1e9;
        if (ad <= ha) {
          asphalt = true;
          float a;
          tex.asphalt.sample(X / tex.asphalt.texel(), Y / tex.asphalt.texel(), tex.asphalt.levelFor(foot), &a);
          // Wheel tracks are polished darker; the crown between them lighter.
          const double inLane = std::abs(std::abs(dd) - 0.5 * road.laneWidth);
          const double tq = std::max(0.0, 1 - (inLane - 0.8) * (inLane - 0.8) / 0.12);
          const float track = 1.0f - 0.12f * static_cast<float>(tq * tq);
          const float v = 0.22f * a * st * track;
          c[0] = v * 1.02f; c[1] = v; c[2] = v * 0.97f;
          const float centreLine = coverage(0.06, dd, fp);
          const float centre = centreLine == 0.f ? 0.f : centreLine * coverage(2.0, std::fmod(s + 1000.0, 12.0) - 2.0, fpd);
          const float edge = coverage(0.075, ad - (th + 0.075), fp);
          if (centre > 0) { paint = centre; paintCol = kYellowPaint; }
          if (edge > paint) { paint = edge; paintCol = kWhitePaint; }
        } else if (ad <= ha + road.shoulderWidth) {
          float gcol[3];
          tex.gravel.sample(X / tex.gravel.texel(), Y / tex.gravel.texel(), tex.gravel.levelFor(foot), gcol);
          for (int k = 0; k < 3; ++k) c[k] = gcol[k] * 1.1f * st;
        } else {
          float gcol[3], dcol[3] = {0, 0, 0};
          tex.grass.sample(X / tex.grass.texel(), Y / tex.grass.texel(), tex.grass.levelFor(foot), gcol);
          const float dirt = std::clamp((st - 1.05f) * 5.f, 0.f, 1.f);
          if (dirt > 0) tex.gravel.sample(X / tex.gravel.texel() * 0.7, Y / tex.gravel.texel() * 0.7, tex.gravel.levelFor(foot / 0.7), dcol);
          else dcol[0] = dcol[1] = dcol[2] = 0;
          for (int k = 0; k < 3; ++k) c[k] = (gcol[k] * (1 - dirt) + dcol[k] * 0.8f * dirt) * 1.25f;
        }
      }
      if (paint > 0) {
        float worn;
        tex.stains.sample(X / 0.05, Y / 0.05, tex.stains.levelFor(foot * 7), &worn);
        float p = paint * std::clamp(0.55f + 0.6f * (worn - 0.8f), 0.3f, 1.f);
        // Suburb: markings worn away in stretches of 3 m, down to a fifth of their paint.
        if (suburb) p *= 0.2f + 0.8f * static_cast<float>(cellUnit(worldSeed, 0x3E4, static_cast<long long>(std::floor(X / 3)),
                                                                     static_cast<long long>(std::floor(Y / 3))));
        mix(c, paintCol, p);
      }
      if (wet && asphalt) {
        // Puddles mirror the overcast sky where the surface's stains are deepest.
        float pd;
        tex.stains.sample(X / (4 * tex.stains.texel()), Y / (4 * tex.stains.texel()), tex.stains.levelFor(foot / 4), &pd);
        const float puddle = std::clamp((pd - 1.08f) * 8.f, 0.f, 1.f);
        const float sky[3] = {0.62f, 0.58f, 0.55f};
        if (puddle > 0) mix(c, sky, 0.7f * puddle);
      }
      if (asphalt) {
        label = kUnannotated;
        if (ok && s >= labMin && s <= labMax && dd >= laneLo && dd <= laneHi) label = kSafe;
      }
      // Light: sky ambient plus sun; shade under trees with sunflecks.
      double light = kAmbient + kSunLight * sunUp * 1.6;
      if (suburb) {
        // Cast shadows (renderShadows), with sunflecks under foliage.
        float sh = m_shadow.ptr<float>(y)[x];
        if (sh > 0.f && sh < 0.95f) {
          float fl;
          tex.dapple.sample(X / tex.dapple.texel(), Y / tex.dapple.texel(), tex.dapple.levelFor(foot), &fl);
          sh *= 1.f - static_cast<float>(std::clamp((fl - 1.35) * 3.0, 0.0, 1.0));
        }
        light = ambient + sunLight * sunUp * 1.6 * (1 - sh);
      }
      if (shade > 0) {
        float fl;
        tex.dapple.sample(X / tex.dapple.texel(), Y / tex.dapple.texel(), tex.dapple.levelFor(foot), &fl);
        const double fleck = std::clamp((fl - 1.35) * 3.0, 0.0, 1.0);
        light = kAmbient * (1 - 0.55 * shade) + kSunLight * sunUp * 1.6 * (1 - shade * (1 - fleck));
      }
      const float hz = static_cast<float>(dist / (dist + hazeDist));
      float* out = rad + 3 * x;
      for (int k = 0; k < 3; ++k) out[k] = static_cast<float>(c[k] * light) * (1 - hz) + kHaze[k] * hz;
      dep[x] = static_cast<float>(lambda);
      lab[x] = label;
    }
  }
}

void FrameRenderer::renderPanels(const VehicleFrame& f, const std::vector<Panel>& moving) {
  const int W = m_k.size.width, H = m_k.size.height;
  const SynthWorld& w = m_world;
  const TextureBank& tex = w.textures();
  const Eigen::Vector3d C = f.camera.position;
  const Eigen::Matrix3d Rt = f.camera.rotation.transpose();
  w.panelsNear(C.x(), C.y(), SynthWorld::kViewDistance, m_near);
  struct Item { const Panel* p; double depth; int x0, x1, y0, y1; };
  std::vector<Item> items;
  items.reserve(m_near.size() + moving.size());
  auto consider = [&](const Panel& p) {
    const Eigen::Vector3d corners[4] = {p.origin, p.origin + p.u, p.origin + p.u + p.v, p.origin + p.v};
    Eigen::Vector3d cam[4];
    for (int k = 0; k < 4; ++k) cam[k] = Rt * (corners[k] - C);
    const Eigen::Vector3d centre = 0.25 * (cam[0] + cam[1] + cam[2] + cam[3]);
    if (centre.norm() > SynthWorld::kViewDistance) return;
    // Clip the quad against the near plane, then take the bounding box of its projection.
    const double zn = 0.2;
    double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
    int kept = 0;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d& a = cam[k];
      const Eigen::Vector3d& b = cam[(k + 1) % 4];
      auto add = [&](const Eigen::Vector3d& q) {
        const double u = m_k.cx + m_k.fx * q.x() / q.z(), v = m_k.cy + m_k.fy * q.y() / q.z();
        x0 = std::min(x0, u); x1 = std::max(x1, u); y0 = std::min(y0, v); y1 = std::max(y1, v);
        ++kept;
      };
      if (a.z() >= zn) add(a);
      if ((a.z() >= zn) != (b.z() >= zn)) add(a + (b - a) * ((zn - a.z()) / (b.z() - a.z())));
    }
    if (kept == 0) return;
    Item it;
    it.p = &p;
    it.depth = std::max(zn, centre.z());
    it.x0 = std::max(0, static_cast<int>(std::floor(x0)));
    it.x1 = std::min(W - 1, static_cast<int>(std::ceil(x1)));
    it.y0 = std::max(0, static_cast<int>(std::floor(y0)));
    it.y1 = std::min(H - 1, static_cast<int>(std::ceil(y1)));
    if (it.x0 > it.x1 || it.y0 > it.y1) return;
    items.push_back(it);
  };
  for (const std::uint32_t i : m_near) consider(w.panels()[i]);
  for (const Panel& p : moving) consider(p);
  // Near to far with a depth buffer: hidden pixels are rejected before any shading.
  std::sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.depth < b.depth; });

  const Eigen::Vector3d sun = w.sun();
  const double hazeDist = isStreetGrid(w.style()) ? 700 : 1100;
  for (const Item& it : items) {
    const Panel& p = *it.p;
    const Eigen::Vector3d n = p.u.cross(p.v);
    const double wdt = p.u.norm(), hgt = p.v.norm();
    const PanelOutline outline(p, tex, wdt, hgt);
    const Eigen::Vector3d uu = p.u / p.u.squaredNorm(), vv = p.v / p.v.squaredNorm();
    const Eigen::Vector3d oc = C - p.origin;
    const double nOC = n.dot(-oc);  // n·(O − C)
    // For ray dir: λ = nOC / (n·dir);  a = (λ dir + C − O)·uu = (nOC (dir·uu) + (oc·uu)(n·dir)) / (n·dir)
    const Eigen::Vector3d A = nOC * uu + oc.dot(uu) * n, Bv = nOC * vv + oc.dot(vv) * n;
    const double nSun = std::abs(n.normalized().dot(Eigen::Vector3d(sun.x(), sun.y(), 0).normalized()));
    const double shade = w.style() == SynthStyle::Mountain ? f.shade * 0.8 : 0.0;
    double light = kAmbient * (1 - 0.5 * shade) + kSunLight * (0.25 + 0.9 * nSun) * (1 - shade);
    if (w.style() == SynthStyle::Suburb) {
      double ambient = kAmbient, sunLight = kSunLight;
      lightOf(w.conditions(), ambient, sunLight);
      light = ambient + sunLight * (0.25 + 0.9 * nSun);
    }
    const double off = (p.seed & 1023) * 7.0;
    const double dDen = n.dot(m_ru), dA = A.dot(m_ru), dB = Bv.dot(m_ru);
    for (int y = it.y0; y <= it.y1; ++y) {
      float* rad = m_radiance.ptr<float>(y);
      float* dep = m_depth.ptr<float>(y);
      double* panelDep = m_panelDepth.ptr<double>(y);
      unsigned char* lab = m_labels.ptr<unsigned char>(y);
      float* blockMax = m_blockMaxDepth.data() + static_cast<std::size_t>(y) * m_blocksPerRow;
      const Eigen::Vector3d rowDir = m_r0 + y * m_rv + it.x0 * m_ru;
      double den = n.dot(rowDir), na = A.dot(rowDir), nb = Bv.dot(rowDir);
      const double dirLen = (rowDir + 0.5 * (it.x1 - it.x0) * m_ru).norm();
      // Only the pixels that can be drawn, and of those only the blocks not
      // hidden behind nearer panels. Both tests are conservative, so exactly
      // the same pixels are drawn as by testing each.
      RowRange range{it.x0, it.x1, false};
      if (!m_testEveryPanelPixel && !drawableRowRange(outline, den, na, nb, dDen, dA, dB, it.x0, it.x1, range)) continue;
      const int xs = range.xs, xe = range.xe;
      const bool blocks = range.monotone;
      // Skipped pixels still advance the incremental sums one step at a time,
      // so that every drawn pixel sees bit-for-bit the values it always did.
      auto advance = [dDen, dA, dB](int steps, double& d, double& a, double& b) {
        double d1 = d, a1 = a, b1 = b;
        for (int k = 0; k < steps; ++k) { d1 += dDen; a1 += dA; b1 += dB; }
        d = d1; a = a1; b = b1;
      };
      advance(xs - it.x0, den, na, nb);
      int drawnLo = W, drawnHi = -1;
      for (int x = xs; x <= xe; ++x, den += dDen, na += dA, nb += dB) {
        if (blocks && (x == xs || (x & (kDepthBlock - 1)) == 0)) {
          // Nearest this panel gets over the block's remaining pixels, with a
          // margin far above rounding: if even that is behind every pixel
          // drawn there, none of them would pass the depth test.
          const int bEnd = std::min(xe, x | (kDepthBlock - 1));
          const double l0 = nOC / den, l1 = nOC / (den + (bEnd - x) * dDen);
          if (std::min(l0, l1) * (1 - 1e-9) >= blockMax[x / kDepthBlock]) {
            advance(bEnd - x, den, na, nb);
            x = bEnd;
            continue;
          }
        }
        if (std::abs(den) < 1e-12) continue;
        const double inv = 1.0 / den;
        const double lambda = nOC * inv;
        if (lambda <= 0.2 || lambda >= dep[x]) continue;
        const double a = na * inv, b = nb * inv;
        if (!outline.covers(a, b)) continue;
        const double foot = lambda * dirLen / m_k.fx;
        const double px = a * wdt, py = b * hgt;
        float c[4] = {p.colour[0], p.colour[1], p.colour[2], 0};
        switch (p.material) {
          case PanelMaterial::Tree:
          case PanelMaterial::Conifer: {
            const double trunkTop = p.param * hgt;
            if (py < trunkTop + 0.3 * (hgt - trunkTop) && std::abs(px - 0.5 * wdt) < 0.015 * wdt + 0.1 &&
                (py < trunkTop || p.material == PanelMaterial::Tree)) {
              float g;
              tex.wall.sample(px / 0.01 + off, py / 0.05, tex.wall.levelFor(foot), &g);
              c[0] = 0.06f * g; c[1] = 0.09f * g; c[2] = 0.13f * g;
            } else {
              float fo[4];
              tex.foliage.sample(px / tex.foliage.texel() + off, py / tex.foliage.texel() + off, tex.foliage.levelFor(foot), fo);
              for (int k = 0; k < 3; ++k) c[k] = fo[k] * p.colour[k] * 1.3f;
            }
            break;
          }
          case PanelMaterial::GrassWall: {
            float gr[4];
            tex.tallGrass.sample(px / tex.tallGrass.texel() + off, (hgt - py) / tex.tallGrass.texel() + off, tex.tallGrass.levelFor(foot), gr);
            for (int k = 0; k < 3; ++k) c[k] = gr[k] * p.colour[k] * 1.2f;
            break;
          }
          case PanelMaterial::Facade: {
            float g;
            tex.wall.sample(px / tex.wall.texel() + off, py / tex.wall.texel(), tex.wall.levelFor(foot), &g);
            const double floorH = p.param;
            const double fy = std::fmod(py, floorH), fx = std::fmod(px + (p.seed % 7) * 0.3, 2.8);
            const bool ground = py < 3.8;
            const bool top = py > hgt - 0.6;
            bool glass = ground ? (fx > 0.3 && fx < 2.5 && py > 0.4 && py < 3.0) : (fx > 0.7 && fx < 2.1 && fy > 0.9 && fy < 2.4);
            if (top) { for (int k = 0; k < 3; ++k) c[k] *= 0.6f * g; }
            else if (glass) {
              const std::uint64_t h = hashSeed(p.seed, static_cast<std::uint64_t>(px / 2.8), static_cast<std::uint64_t>(py / floorH));
              const float v = 0.10f + 0.25f * static_cast<float>(h & 255) / 255.f;
              c[0] = v * 1.25f; c[1] = v * 1.05f; c[2] = v * 0.9f;
            } else for (int k = 0; k < 3; ++k) c[k] *= g;
            break;
          }
          case PanelMaterial::CarBody:
          case PanelMaterial::CarFront: {
            const double rel = py / hgt;
            const bool side = p.material == PanelMaterial::CarBody;
            if (rel > 0.58 && rel < 0.95 && (side ? (a > 0.18 && a < 0.82 && std::abs(a - 0.5) > 0.02) : (a > 0.08 && a < 0.92))) {
              c[0] = 0.09f; c[1] = 0.08f; c[2] = 0.08f;
            } else if (rel < 0.28) {
              const double w1 = (a - 0.2) * wdt, w2 = (a - 0.8) * wdt, hh = py - 0.33;
              const bool tyre = side && (w1 * w1 + hh * hh < 0.11 || w2 * w2 + hh * hh < 0.11);
              if (tyre || rel < 0.12) { c[0] = c[1] = c[2] = 0.03f; }
            } else if (!side && rel > 0.40 && rel < 0.52 && (a < 0.16 || a > 0.84)) {
              c[0] = 0.25f; c[1] = 0.55f; c[2] = 0.9f;
            }
            break;
          }
          case PanelMaterial::Post: {
            if (p.param > 0 && py > 0.72 && py < 0.9) { c[0] = c[1] = c[2] = 0.04f; }
            if (p.param > 0 && py > 0.78 && py < 0.86) { c[0] = 0.1f; c[1] = 0.45f; c[2] = 1.2f; }
            break;
          }
          case PanelMaterial::GuardRail: {
            const float v = static_cast<float>(0.75 + 0.35 * std::sin(2 * M_PI * b * 2.0));
            for (int k = 0; k < 3; ++k) c[k] *= v;
            break;
          }
          case PanelMaterial::Rock: {
            float gr[3];
            tex.gravel.sample(px / 0.03 + off, py / 0.03, tex.gravel.levelFor(foot * 2), gr);
            for (int k = 0; k < 3; ++k) c[k] = c[k] * gr[k] * 3.0f;
            break;
          }
          case PanelMaterial::Sign: {
            const double dd = std::abs(a - 0.5) + std::abs(b - 0.5);
            if (dd > 0.44) { c[0] = c[1] = c[2] = 0.05f; }
            else if (std::abs((a - 0.5) * 1.6 - std::abs(b - 0.5) * 1.4) < 0.09) { c[0] = c[1] = c[2] = 0.04f; }
            break;
          }
          case PanelMaterial::Person: {
            const double rel = py / hgt;
            if (rel > 0.87) {  // head
              const float skin = p.param;
              c[0] = 0.32f * skin; c[1] = 0.42f * skin; c[2] = 0.6f * skin;
            } else if (rel < 0.47) {  // trousers, from the seed
              const float t = 0.06f + 0.2f * static_cast<float>(p.seed % 5) / 4.f;
              c[0] = t * 1.3f; c[1] = t; c[2] = t * 0.9f;
            }
            break;
          }
          case PanelMaterial::Pole: {
            float g;
            tex.wall.sample(px / 0.02 + off, py / 0.02, tex.wall.levelFor(foot), &g);
            for (int k = 0; k < 3; ++k) c[k] *= g;
            break;
          }
        }
        const double dist = lambda * dirLen;
        const float hz = static_cast<float>(dist / (dist + hazeDist));
        float* out = rad + 3 * x;
        for (int k = 0; k < 3; ++k) out[k] = static_cast<float>(c[k] * light) * (1 - hz) + kHaze[k] * hz;
        dep[x] = static_cast<float>(lambda);
        panelDep[x] = lambda;
        lab[x] = kUnsafe;
        drawnLo = std::min(drawnLo, x);
        drawnHi = x;
      }
      for (int j = drawnLo / kDepthBlock; j <= drawnHi / kDepthBlock && drawnHi >= 0; ++j) {
        const int b0 = j * kDepthBlock, b1 = std::min(W, b0 + kDepthBlock);
        blockMax[j] = *std::max_element(dep + b0, dep + b1);
      }
    }
  }
}

void FrameRenderer::finish(const VehicleFrame& f, std::uint64_t noiseSeed, cv::Mat& bgr) {
  const int W = m_k.size.width, H = m_k.size.height;
  // Motion blur from the camera's rotation during the exposure.
  const double lh = std::abs(f.cameraYawRate) * f.exposureTime * m_k.fx;
  const double lv = std::abs(f.cameraPitchRate) * f.exposureTime * m_k.fy;
  const int kh = static_cast<int>(std::lround(lh)), kv = static_cast<int>(std::lround(lv));
  if (kh >= 2 || kv >= 2) cv::blur(m_radiance, m_radiance, cv::Size(std::max(1, kh), std::max(1, kv)));
  cv::GaussianBlur(m_radiance, m_radiance, cv::Size(3, 3), 0.65);
  // Sun glare: a bright disc, a halo and a veil over the whole frame when the
  // sun is near the view.
  const Eigen::Vector3d sunCam = f.camera.rotation.transpose() * m_world.sun();
  double glare = 0, sx = 0, sy = 0;
  if (sunCam.z() > 0.2) {
    sx = m_k.cx + m_k.fx * sunCam.x() / sunCam.z();
    sy = m_k.cy + m_k.fy * sunCam.y() / sunCam.z();
    glare = std::pow(sunCam.z(), 6.0);
  }
  const double gain = f.exposureGain;
  const double noiseScale = std::pow(std::max(1.0, gain), 0.6);
  SynthRandom r(noiseSeed);
  const std::size_t mask = (std::size_t(1) << kNoiseBits) - 1;
  const std::size_t o1 = r.next() & mask, o2 = r.next() & mask;
  static const std::vector<float> lut = [] {
    std::vector<float> t(4096);
    for (int i = 0; i < 4096; ++i) {
      const double x = i / 1024.0;
      t[static_cast<std::size_t>(i)] = static_cast<float>(std::min(255.0, 215.0 * std::pow(x / (1 + 0.18 * x), 1 / 2.2)));
    }
    return t;
  }();
  // Per-frame tables: glare by distance from the sun's image, noise sigma by output level.
  std::vector<float> glareByRadius;
  if (glare > 0.01) {
    const double halo1 = 0.05 * m_k.fx, halo2 = 0.35 * m_k.fx, disc = 0.012 * m_k.fx;
    const int maxR = static_cast<int>(std::hypot(W, H) + std::hypot(sx - m_k.cx, sy - m_k.cy)) + 2;
    glareByRadius.resize(static_cast<std::size_t>(maxR));
    for (int i = 0; i < maxR; ++i)
      glareByRadius[static_cast<std::size_t>(i)] =
          static_cast<float>(glare * ((i < disc ? 30.0 : 0.0) + 2.0 * std::exp(-i / halo1) + 0.3 * std::exp(-i / halo2) + 0.05));
  }
  float sigmaOf[256];
  for (int i = 0; i < 256; ++i) sigmaOf[i] = static_cast<float>(std::sqrt(1.0 + 0.045 * i) * noiseScale * 0.7071);
  // Sigma straight from the radiance index, beside the tone curve rather than after it.
  std::array<float, 4096> sigmaByIndex;
  for (std::size_t i = 0; i < sigmaByIndex.size(); ++i) sigmaByIndex[i] = sigmaOf[static_cast<int>(lut[i])];
  bgr.create(H, W, CV_8UC3);
  const float g = static_cast<float>(gain);
  // Suburb: the camera's white balance of this frame, and dusk's warm light.
  const bool balanced = m_world.style() == SynthStyle::Suburb;
  float balance[3] = {1, 1, 1};
  if (balanced) {
    const float dusk[3] = {0.72f, 0.88f, 1.12f};
    for (int k = 0; k < 3; ++k)
      balance[k] = static_cast<float>(f.whiteBalance[k]) * (m_world.conditions() == SynthConditions::Dusk ? dusk[k] : 1.f);
  }
  // Plain pointers: the byte stores below may alias anything, which would make
  // the compiler reload every table's address from the vectors for each byte.
  const float* const lutData = lut.data();
  const float* const noise1 = m_noise.data();
  const float* const noise2 = m_noise2.data();
  const float* const fixedPattern = m_fixedPattern.data();
  const float* const vignette = m_vignette.data();
  const float* const glareData = glareByRadius.data();
  const std::size_t glareSize = glareByRadius.size();
  for (int y = 0; y < H; ++y) {
    const float* rad = m_radiance.ptr<float>(y);
    unsigned char* out = bgr.ptr<unsigned char>(y);
    const double dy2 = (y - sy) * (y - sy);
    for (int x = 0; x < W; ++x) {
      const std::size_t pi = static_cast<std::size_t>(y) * W + x;
      float add = 0;
      if (glareSize != 0) {
        const std::size_t ri = static_cast<std::size_t>(std::sqrt((x - sx) * (x - sx) + dy2));
        add = ri < glareSize ? glareData[ri] : 0.f;
      }
      const float v = vignette[pi] * g;
      for (int k = 0; k < 3; ++k) {
        const float lin = (balanced ? rad[3 * x + k] * v * balance[k] : rad[3 * x + k] * v) + add * (k == 0 ? 0.9f : 1.0f);
        const int li = std::clamp(static_cast<int>(lin * 1024.f), 0, 4095);
        const float val = lutData[li];
        const std::size_t ni = pi * 3 + static_cast<std::size_t>(k);
        // Two tables read at random offsets (a new combination every frame) plus a fixed pattern.
        const float noise = sigmaByIndex[static_cast<std::size_t>(li)] * (noise1[(ni + o1) & mask] + noise2[(ni + o2) & mask]) +
                            0.6f * fixedPattern[ni];
        const float q = val + noise + 0.5f;
        out[3 * x + k] = static_cast<unsigned char>(static_cast<int>(std::min(std::max(q, 0.f), 255.f)));
      }
    }
  }
}

void FrameRenderer::render(const VehicleFrame& f, const std::vector<Panel>& moving, std::uint64_t noiseSeed, cv::Mat& bgr,
                           cv::Mat& labels) {
  const Eigen::Matrix3d& R = f.camera.rotation;
  m_ru = R * Eigen::Vector3d(1 / m_k.fx, 0, 0);
  m_rv = R * Eigen::Vector3d(0, 1 / m_k.fy, 0);
  m_r0 = R * Eigen::Vector3d(-m_k.cx / m_k.fx, -m_k.cy / m_k.fy, 1);
  m_depth.setTo(cv::Scalar(kInf));
  m_panelDepth.setTo(cv::Scalar(std::numeric_limits<double>::infinity()));
  m_labels.setTo(cv::Scalar(kUnsafe));
  std::fill(m_blockMaxDepth.begin(), m_blockMaxDepth.end(), kInf);
  // Panels first, so the ground shades only the pixels no panel hides. The
  // result is bit-identical to drawing the ground first: panelDepth keeps each
  // panel's exact depth for the ground's test.
  renderPanels(f, moving);
  if (m_world.style() == SynthStyle::Suburb) renderShadows(f);
  renderGround(f);
  renderSky(f);  // only where nothing nearer was drawn
  finish(f, noiseSeed, bgr);
  m_labels.copyTo(labels);
}

}  // namespace digihead
