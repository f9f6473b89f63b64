// PNG writing (see png_file.h).
#include "png_file.h"

#include <png.h>

#include <cerrno>
#include <cstring>
#include <vector>

namespace choreo::render_gl {

sdk::Status WritePng(const std::string& path, const sdk::Image& image) {
  if (image.width < 1 || image.height < 1 ||
      image.rgba.size() != static_cast<size_t>(image.width) * image.height * 4) {
    return sdk::Status::Error("cannot write '" + path + "': the image is empty or mis-sized");
  }
  // drop alpha: a packed RGB copy
  std::vector<uint8_t> rgb(static_cast<size_t>(image.width) * image.height * 3);
  for (size_t k = 0, n = rgb.size() / 3; k < n; ++k) {
    std::memcpy(&rgb[3 * k], &image.rgba[4 * k], 3);
  }
  // libpng's simplified API takes the rows top first, as Image keeps them
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  errno = 0;
  if (!png_image_write_to_file(&png, path.c_str(), 0, rgb.data(), 0, nullptr)) {
    std::string why = png.message;
    if (errno != 0) why += std::string(" (") + std::strerror(errno) + ")";
    png_image_free(&png);
    return sdk::Status::Error("cannot write '" + path + "': " + why);
  }
  return sdk::Status::Ok();
}

}  // namespace choreo::render_gl
