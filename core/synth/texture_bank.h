#pragma once

#include <cstdint>

#include "synth/mip_texture.h"

namespace digihead {

/// The procedural textures of a synthetic world, made once from the route
/// seed. Each is rich in small-scale detail (aggregate, blades, leaves), so a
/// point tracker finds corners near the camera, while the mip pyramid makes
/// far surfaces smooth as a real lens and sensor would.
struct TextureBank {
  MipTexture asphalt;    ///< grey, 1.2 cm texels: aggregate and speckle
  MipTexture stains;     ///< grey, 35 cm texels: patches, wear, repairs (breaks tiling)
  MipTexture grass;      ///< RGB, 2 cm: short blades, dirt spots
  MipTexture gravel;     ///< RGB, 1.5 cm: shoulders, dirt
  MipTexture foliage;    ///< RGB, 3.5 cm: leaf clusters
  MipTexture foliageAlpha;    ///< grey, same texels: leaf-cluster density (ragged canopy outlines)
  MipTexture tallGrass;  ///< RGB, 1.2 cm: vertical blades
  MipTexture tallGrassAlpha;  ///< grey, same texels: blade coverage
  MipTexture wall;       ///< grey, 2 cm: stucco, concrete, paving grain
  MipTexture dapple;     ///< grey, 12 cm: sunflecks under trees
  MipTexture clouds;     ///< grey, angular texels (2π/512 rad), tileable in azimuth

  static TextureBank generate(std::uint64_t seed);
};

}  // namespace digihead
