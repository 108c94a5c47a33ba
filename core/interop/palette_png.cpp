#include "interop/palette_png.h"

#include <csetjmp>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <png.h>

#include "common/error.h"

namespace digihead {

namespace {

// The reader uses libpng's full API: the simplified one may rebuild a colour
// map on reading, and the indices must come back as stored.
struct ReadContext {
  std::span<const unsigned char> bytes;
  std::size_t at = 0;
  char message[256] = {};
};

void readFromMemory(png_structp png, png_bytep out, png_size_t length) {
  auto* ctx = static_cast<ReadContext*>(png_get_io_ptr(png));
  if (ctx->bytes.size() - ctx->at < length) png_error(png, "file ends early");
  std::memcpy(out, ctx->bytes.data() + ctx->at, length);
  ctx->at += length;
}

void onError(png_structp png, png_const_charp message) {
  auto* ctx = static_cast<ReadContext*>(png_get_error_ptr(png));
  std::strncpy(ctx->message, message, sizeof ctx->message - 1);
  png_longjmp(png, 1);
}

void onWarning(png_structp, png_const_charp) {}

// After setjmp is armed: reads the header, the palette and the rows. Returns
// an error text or nullptr; libpng errors longjmp out of here.
const char* readBody(png_structp png, png_infop info, PalettePng& out, std::string& failure) {
  png_uint_32 width = 0, height = 0;
  int depth = 0, colourType = 0;
  png_read_info(png, info);
  png_get_IHDR(png, info, &width, &height, &depth, &colourType, nullptr, nullptr, nullptr);
  if (colourType != PNG_COLOR_TYPE_PALETTE) {
    failure = "is not an indexed-colour (palette) PNG (colour type " + std::to_string(colourType) + ")";
    return failure.c_str();
  }
  if (width > 1u << 15 || height > 1u << 15) return "is larger than 32768 pixels on a side";
  if (depth < 8) png_set_packing(png);
  png_colorp plte = nullptr;
  int entries = 0;
  png_get_PLTE(png, info, &plte, &entries);
  out.palette.clear();
  for (int i = 0; i < entries; ++i) out.palette.emplace_back(plte[i].red, plte[i].green, plte[i].blue);
  out.indices.create(static_cast<int>(height), static_cast<int>(width), CV_8UC1);
  const int passes = png_set_interlace_handling(png);
  png_read_update_info(png, info);
  for (int pass = 0; pass < passes; ++pass)
    for (png_uint_32 y = 0; y < height; ++y) png_read_row(png, out.indices.ptr<unsigned char>(static_cast<int>(y)), nullptr);
  png_read_end(png, nullptr);
  return nullptr;
}

// Nothing with a destructor is created between setjmp and the longjmp that
// may return to it (readBody's locals are plain).
const char* decodeInto(ReadContext& ctx, PalettePng& out, std::string& failure) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &ctx, onError, onWarning);
  if (!png) return "libpng cannot start";
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    return "libpng cannot start";
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return ctx.message;
  }
  png_set_read_fn(png, &ctx, readFromMemory);
  const char* error = readBody(png, info, out, failure);
  png_destroy_read_struct(&png, &info, nullptr);
  return error;
}

struct WriteContext {
  std::vector<unsigned char>* bytes = nullptr;
  char message[256] = {};
};

void writeToMemory(png_structp png, png_bytep data, png_size_t length) {
  auto* ctx = static_cast<WriteContext*>(png_get_io_ptr(png));
  ctx->bytes->insert(ctx->bytes->end(), data, data + length);
}

void flushNothing(png_structp) {}

void onWriteError(png_structp png, png_const_charp message) {
  auto* ctx = static_cast<WriteContext*>(png_get_error_ptr(png));
  std::strncpy(ctx->message, message, sizeof ctx->message - 1);
  png_longjmp(png, 1);
}

// After setjmp is armed: header, palette, rows. Label images are flat, so
// no row filter and zlib's run-length strategy at its fastest level give
// small files at a fraction of the default's time.
void writeBody(png_structp png, png_infop info, const cv::Mat& indices, const png_color* palette, int entries) {
  png_set_IHDR(png, info, static_cast<png_uint_32>(indices.cols), static_cast<png_uint_32>(indices.rows), 8,
               entries > 0 ? PNG_COLOR_TYPE_PALETTE : PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  if (entries > 0) png_set_PLTE(png, info, palette, entries);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
  png_set_compression_level(png, 1);
  png_set_compression_strategy(png, 3);  // Z_RLE
  png_write_info(png, info);
  for (int y = 0; y < indices.rows; ++y) png_write_row(png, indices.ptr<unsigned char>(y));
  png_write_end(png, nullptr);
}

const char* encodeInto(WriteContext& ctx, const cv::Mat& indices, const png_color* palette, int entries) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &ctx, onWriteError, onWarning);
  if (!png) return "libpng cannot start";
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    return "libpng cannot start";
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return ctx.message;
  }
  png_set_write_fn(png, &ctx, writeToMemory, flushNothing);
  writeBody(png, info, indices, palette, entries);
  png_destroy_write_struct(&png, &info);
  return nullptr;
}

std::vector<unsigned char> encode(const cv::Mat& indices, std::span<const cv::Vec3b> palette) {
  if (indices.type() != CV_8UC1 || indices.empty()) throw std::invalid_argument("PNG: the image must be non-empty, 8-bit, one channel");
  std::vector<png_color> plte;
  for (const cv::Vec3b& c : palette) plte.push_back({c[0], c[1], c[2]});
  std::vector<unsigned char> bytes;
  bytes.reserve(static_cast<std::size_t>(indices.total()) / 8 + 1024);
  WriteContext ctx;
  ctx.bytes = &bytes;
  if (const char* error = encodeInto(ctx, indices, plte.data(), static_cast<int>(plte.size())))
    throw std::runtime_error(std::string("PNG: libpng: ") + error);
  return bytes;
}

}  // namespace

std::vector<unsigned char> encodePalettePng(const cv::Mat& indices, std::span<const cv::Vec3b> palette) {
  if (palette.empty() || palette.size() > 256) throw std::invalid_argument("palette PNG: the palette must hold 1 to 256 colours");
  double maxIndex = 0;
  cv::minMaxLoc(indices, nullptr, &maxIndex);
  if (maxIndex >= static_cast<double>(palette.size()))
    throw std::invalid_argument("palette PNG: index " + std::to_string(static_cast<int>(maxIndex)) + " is beyond the palette");
  return encode(indices, palette);
}

std::vector<unsigned char> encodeGreyPng(const cv::Mat& grey) { return encode(grey, {}); }

PalettePng decodePalettePng(std::span<const unsigned char> bytes, const std::string& name) {
  ReadContext ctx;
  ctx.bytes = bytes;
  PalettePng out;
  std::string failure;
  if (bytes.size() < 8 || png_sig_cmp(bytes.data(), 0, 8) != 0) throw InputError(name, "", "is not a PNG file");
  if (const char* error = decodeInto(ctx, out, failure)) throw InputError(name, "", error);
  return out;
}

PalettePng readPalettePng(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot be opened");
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return decodePalettePng(bytes, path.string());
}

}  // namespace digihead
