// SPDX-License-Identifier: MIT
// bench_map_exr FILE W H OUT: the raw float32 R, G, B map that `bench_ducc map` writes, as a
// float OpenEXR (ZIP), for bench/peers to give to the tools that read image files (cmgen,
// shbake project). A program of its own so that bench_ducc links no OpenImageIO.
#include <OpenImageIO/imageio.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: bench_map_exr FILE W H OUT\n");
    return 1;
  }
  const int w = std::atoi(argv[2]), h = std::atoi(argv[3]);
  std::vector<float> rgb(std::size_t{3} * static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  std::ifstream in(argv[1], std::ios::binary);
  in.read(reinterpret_cast<char*>(rgb.data()), static_cast<std::streamsize>(rgb.size() * sizeof(float)));
  const std::string out_path = argv[4];
  auto out = OIIO::ImageOutput::create(out_path);
  OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::FLOAT);
  spec.attribute("compression", "zip");
  if (!in || !out || !out->open(out_path, spec) || !out->write_image(OIIO::TypeDesc::FLOAT, rgb.data()) ||
      !out->close()) {
    std::fprintf(stderr, "bench_map_exr: cannot convert %s to %s\n", argv[1], out_path.c_str());
    return 2;
  }
  return 0;
}
