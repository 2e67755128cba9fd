#include "io/exr_io.h"

#include <radiant/error.h>
#include <radiant/memory_budget.h>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfPartType.h>
#include <ImfStringAttribute.h>
#include <ImfThreading.h>

#include <algorithm>
#include <cstdio>
#include <utility>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <fstream>
#include <thread>

namespace radiant {

namespace {

// OpenEXR's own thread pool compresses and decompresses the scanline blocks
// in parallel, one thread per core, as OpenImageIO set it up before. The
// bytes written do not depend on the count.
void use_all_cores() {
  const unsigned cores = std::thread::hardware_concurrency();
  Imf::setGlobalThreadCount(int(std::clamp(cores, 1u, 64u)));
}

// " (the OS's reason)" for a failure that set errno, else nothing.
std::string os_error_suffix(int err) { return err != 0 ? std::string(" (") + std::strerror(err) + ")" : ""; }

// The local time as OpenImageIO stamps its EXRs ("capDate", "YYYY:MM:DD hh:mm:ss").
std::string capture_date() {
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  char text[32];
  std::strftime(text, sizeof text, "%Y:%m:%d %H:%M:%S", &local);
  return text;
}

// Where OpenImageIO puts a channel within its layer (the name up to the last
// '.'): the colour and alpha names first, in this order, the others after.
// An EXR stores its channels sorted by name; OpenImageIO (2.4, exrinput.cpp)
// reorders them like this, and read_image() keeps to its order.
int special_rank(const std::string& suffix) {
  static constexpr const char* kSpecial[] = {"R",  "Red", "G",  "Green", "B",  "Blue", "Y",     "real", "imag", "A",
                                             "Alpha", "AR", "RA", "AG",  "GA", "AB", "BA", "Z", "Depth", "Zback"};
  for (size_t i = 0; i < std::size(kSpecial); ++i)
    if (strcasecmp(suffix.c_str(), kSpecial[i]) == 0) return int(i);
  return int(std::size(kSpecial));
}

struct ChannelKey {
  std::string name, layer, suffix;
  int rank;
  Imf::PixelType type;
};

std::vector<ChannelKey> ordered_channels(const Imf::ChannelList& list, const std::string& path) {
  std::vector<ChannelKey> keys;
  for (auto it = list.begin(); it != list.end(); ++it) {
    if (it.channel().xSampling != 1 || it.channel().ySampling != 1)
      throw InputError(path + ": channel " + it.name() + " is subsampled, which radiant does not read");
    const std::string name = it.name();
    const size_t dot = name.rfind('.');
    ChannelKey key{name, dot == std::string::npos ? "" : name.substr(0, dot),
                   dot == std::string::npos ? name : name.substr(dot + 1), 0, it.channel().type};
    key.rank = special_rank(key.suffix);
    keys.push_back(std::move(key));
  }
  std::stable_sort(keys.begin(), keys.end(), [](const ChannelKey& a, const ChannelKey& b) {
    if (a.layer != b.layer) return a.layer < b.layer;
    if (a.rank != b.rank) return a.rank < b.rank;
    return a.suffix < b.suffix;
  });
  return keys;
}

// An output stream for OpenEXR that reports every failed write with the OS's
// reason, including those of the final flush: OpenEXR's own file stream
// cannot, once its OutputFile is gone.
class CheckedFile final : public Imf::OStream {
 public:
  CheckedFile(const std::string& file, const std::string& name)
      : Imf::OStream(file.c_str()), m_name(name), m_file(std::fopen(file.c_str(), "wb")) {
    if (!m_file) throw RenderError(name + ": cannot open for writing" + os_error_suffix(errno));
  }
  ~CheckedFile() override {
    if (m_file) std::fclose(m_file);
  }
  CheckedFile(const CheckedFile&) = delete;
  CheckedFile& operator=(const CheckedFile&) = delete;
  void write(const char c[], int n) override {
    if (m_error == 0 && std::fwrite(c, 1, size_t(n), m_file) != size_t(n)) m_error = errno != 0 ? errno : EIO;
    check();
  }
  uint64_t tellp() override { return uint64_t(ftello(m_file)); }
  void seekp(uint64_t pos) override {
    if (m_error == 0 && fseeko(m_file, off_t(pos), SEEK_SET) != 0) m_error = errno;
    check();
  }
  // Flushes and closes the file; throws RenderError if any write failed.
  void close() {
    FILE* f = std::exchange(m_file, nullptr);
    errno = 0;
    if (std::fclose(f) != 0 && m_error == 0) m_error = errno != 0 ? errno : EIO;
    check();
  }
  // Throws RenderError if a write has failed.
  void check() const {
    if (m_error != 0) throw RenderError(m_name + ": writing failed: cannot write the data" + os_error_suffix(m_error));
  }

 private:
  std::string m_name;
  FILE* m_file;
  int m_error = 0;
};

// The pixels of part 0, given its header.
Image read_pixels(Imf::InputFile& file, const std::string& path) {
  const Imf::Header& header = file.header();
  const Imath::Box2i window = header.dataWindow();
  const int64_t w = int64_t(window.max.x) - window.min.x + 1, h = int64_t(window.max.y) - window.min.y + 1;
  const std::vector<ChannelKey> keys = ordered_channels(header.channels(), path);
  if (w <= 0 || h <= 0 || keys.empty() || w > INT32_MAX || h > INT32_MAX)
    throw InputError(path + ": empty image (" + std::to_string(std::max<int64_t>(w, 0)) + "x" +
                     std::to_string(std::max<int64_t>(h, 0)) + ", " + std::to_string(keys.size()) + " channels)");
  // The same budget as for any other format.
  check_image_allocation(uint64_t(w), uint64_t(h), keys.size(), path);

  std::vector<std::string> names, uint_names;
  for (const ChannelKey& k : keys) (k.type == Imf::UINT ? uint_names : names).push_back(k.name);
  Image image(int(w), int(h), names);
  image.uint_channels = uint_names;
  image.uint_planes.assign(uint_names.size(), std::vector<uint32_t>(size_t(w) * size_t(h)));
  // Each channel lands straight in its plane: float (half converted), or
  // exactly as stored when unsigned.
  Imf::FrameBuffer frame;
  size_t nf = 0, nu = 0;
  for (const ChannelKey& k : keys) {
    if (k.type == Imf::UINT)
      frame.insert(k.name, Imf::Slice::Make(Imf::UINT, image.uint_planes[nu++].data(), window, sizeof(uint32_t)));
    else
      frame.insert(k.name, Imf::Slice::Make(Imf::FLOAT, image.planes[nf++].data(), window, sizeof(float)));
  }
  file.setFrameBuffer(frame);
  file.readPixels(window.min.y, window.max.y);

  // Single-channel and grey images read as grey (read_image makes them RGB).
  if (keys.size() == 1 || (keys.size() == 2 && keys[1].name == "A")) {
    if (keys[0].type == Imf::UINT)
      image.uint_channels[0] = "Y";
    else
      image.channels[0] = "Y";
  }
  for (auto it = header.begin(); it != header.end(); ++it) {
    const std::string name = it.name();
    const auto* text = dynamic_cast<const Imf::StringAttribute*>(&it.attribute());
    // An empty string reads as no attribute at all, as OpenImageIO had it.
    if (text && !text->value().empty() && name.rfind("radiant:", 0) == 0) image.metadata[name.substr(8)] = text->value();
  }
  return image;
}

}  // namespace

bool is_exr_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char magic[4] = {};
  in.read(reinterpret_cast<char*>(magic), 4);
  return in.gcount() == 4 && magic[0] == 0x76 && magic[1] == 0x2f && magic[2] == 0x31 && magic[3] == 0x01;
}

void write_exr(const Image& image, const std::string& file, const std::string& name) {
  // The header OpenImageIO wrote: the data and display windows of the
  // image, pixel aspect 1, screen window (0, 0) and 1, increasing y.
  Imf::Header header(image.width, image.height);
  header.compression() = Imf::ZIP_COMPRESSION;
  header.insert("capDate", Imf::StringAttribute(capture_date()));
  for (const auto& [key, value] : image.metadata) header.insert("radiant:" + key, Imf::StringAttribute(value));
  Imf::FrameBuffer frame;
  const size_t row = sizeof(float) * size_t(image.width);
  for (size_t c = 0; c < image.channels.size(); ++c) {
    header.channels().insert(image.channels[c], Imf::Channel(Imf::FLOAT));
    frame.insert(image.channels[c],
                 Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(const_cast<float*>(image.planes[c].data())),
                            sizeof(float), row));
  }
  for (size_t c = 0; c < image.uint_channels.size(); ++c) {
    header.channels().insert(image.uint_channels[c], Imf::Channel(Imf::UINT));
    frame.insert(image.uint_channels[c],
                 Imf::Slice(Imf::UINT, reinterpret_cast<char*>(const_cast<uint32_t*>(image.uint_planes[c].data())),
                            sizeof(uint32_t), row));
  }
  use_all_cores();
  CheckedFile stream(file, name);
  try {
    Imf::OutputFile out(stream, header);
    out.setFrameBuffer(frame);
    out.writePixels(image.height);
  } catch (const RenderError&) {
    throw;
  } catch (const std::exception& e) {
    stream.check();  // the OS's reason, when a write failed
    throw RenderError(name + ": writing failed: " + e.what());
  }
  // OpenEXR writes the offset table when the file object goes, and cannot
  // report a failure there: the stream remembers it.
  stream.close();
}

Image read_exr(const std::string& path) {
  use_all_cores();
  try {
    Imf::InputFile file(path.c_str());
    if (file.header().hasType() && Imf::isDeepData(file.header().type()))
      throw InputError(path + ": a deep image, not a flat one");
    return read_pixels(file, path);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path + ": cannot read the image: " + e.what());
  }
}

}  // namespace radiant
