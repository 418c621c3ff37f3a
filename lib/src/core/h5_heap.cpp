// Structural checks of HDF5 global heap collections, made before libhdf5 reads variable-length
// strings from them. libhdf5 1.10 trusts the sizes stored in a collection: an object of size 0
// in the free-space slot makes its collection decoder loop for ever, and an object larger than
// its collection, or larger than the string that refers to it, is copied past the end of a
// buffer. A corrupted table must be an InputError instead. The layouts checked here are those
// of the HDF5 File Format Specification, version 3.0, sections III.E ("Global Heap") and
// IV.A.2.i/IV.B ("Variable-length" datatype, dataset storage of a global heap ID).
#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <string_view>
#include <utility>
#include <vector>

#include "aerorom/error.hpp"
#include "core/h5.hpp"

namespace aerorom::h5 {
namespace {

constexpr char kSignature[4] = {'G', 'C', 'O', 'L'};
constexpr std::uint64_t kMaxCollection = std::uint64_t{1} << 30;  // bytes; far above any heap aerorom reads

struct Sizes {
  unsigned addr = 8;       // "size of offsets" of the superblock
  unsigned len = 8;        // "size of lengths"
  std::uint64_t base = 0;  // base address: the user block size
  std::uint64_t file = 0;  // file size in bytes
};

std::uint64_t decode(const unsigned char* p, unsigned n) {  // little-endian, as HDF5 stores it
  std::uint64_t v = 0;
  for (unsigned i = n; i-- > 0;) v = (v << 8) | p[i];
  return v;
}

Sizes sizes_of(hid_t file, const std::string& path, const std::string& disk) {
  Sizes s;
  Handle fcpl(H5Fget_create_plist(file));
  std::size_t a = 8, l = 8;
  hsize_t ub = 0;
  if (!fcpl || H5Pget_sizes(fcpl.id(), &a, &l) < 0 || H5Pget_userblock(fcpl.id(), &ub) < 0 || a < 2 || a > 8 || l < 2 ||
      l > 8)
    throw InputError(path, "", "unreadable superblock sizes (file corrupt)");
  s.addr = static_cast<unsigned>(a);
  s.len = static_cast<unsigned>(l);
  s.base = ub;
  std::ifstream in(disk, std::ios::binary | std::ios::ate);
  if (!in) throw InputError(path, "", "cannot be read");
  s.file = static_cast<std::uint64_t>(in.tellg());
  return s;
}

std::string read_bytes(std::ifstream& in, std::uint64_t offset, std::uint64_t n) {
  std::string buf(static_cast<std::size_t>(n), '\0');
  in.clear();
  in.seekg(static_cast<std::streamoff>(offset));
  in.read(buf.data(), static_cast<std::streamsize>(n));
  if (static_cast<std::uint64_t>(in.gcount()) != n) buf.clear();
  return buf;
}

[[noreturn]] void corrupt(const std::string& path, std::uint64_t at, const std::string& what) {
  throw InputError(path, fmt::format("global heap at byte {}", at),
                   what + " (file corrupt or truncated; restore or regenerate it)");
}

// The objects of a collection: (index, size), sorted by index.
using Objects = std::vector<std::pair<unsigned, std::uint64_t>>;

// Walk one collection the way libhdf5's decoder does, refusing every layout on which it would
// loop or overrun. Returns its objects.
Objects walk_collection(std::ifstream& in, const Sizes& s, std::uint64_t at, const std::string& path) {
  const std::uint64_t hdr = 8 + s.len, objhdr = 8 + s.len;
  if (at > s.file || s.file - at < hdr) corrupt(path, at, "collection header past the end of the file");
  const std::string head = read_bytes(in, at, hdr);
  if (head.size() != hdr || std::memcmp(head.data(), kSignature, 4) != 0)
    corrupt(path, at, "a string refers to a global heap collection that is not there");
  const std::uint64_t size = decode(reinterpret_cast<const unsigned char*>(head.data()) + 8, s.len);
  if (head[4] != 1) return {};  // libhdf5 refuses other versions itself
  if (size < hdr || size > kMaxCollection || size > s.file - at)
    corrupt(path, at, fmt::format("collection size {} does not fit the file", size));
  const std::string c = read_bytes(in, at, size);
  if (c.size() != size) corrupt(path, at, "collection cannot be read");
  const auto* u = reinterpret_cast<const unsigned char*>(c.data());
  Objects objects;
  std::uint64_t p = hdr;
  while (p < size && size - p >= objhdr) {
    const unsigned idx = static_cast<unsigned>(decode(u + p, 2));
    const std::uint64_t n = decode(u + p + 8, s.len);
    if (n > size - p) corrupt(path, at + p, fmt::format("object {} of {} bytes overruns its collection", idx, n));
    const std::uint64_t need = idx > 0 ? objhdr + ((n + 7) & ~std::uint64_t{7}) : n;
    if (need < objhdr || need > size - p)
      corrupt(path, at + p, fmt::format("object {} has an impossible size {}", idx, n));
    if (idx > 0) objects.emplace_back(idx, n);
    p += need;
  }
  std::sort(objects.begin(), objects.end());
  const auto twice = std::adjacent_find(objects.begin(), objects.end(),
                                        [](const auto& a, const auto& b) { return a.first == b.first; });
  if (twice != objects.end()) corrupt(path, at, fmt::format("object {} stored twice", twice->first));
  return objects;
}

}  // namespace

void check_global_heaps(hid_t file, const std::string& path) {
  const Sizes s = sizes_of(file, path, path);
  std::ifstream in(path, std::ios::binary);
  std::ifstream walk(path, std::ios::binary);  // the collections' reads, apart from the scan's position
  constexpr std::size_t kBlock = std::size_t{1} << 20;
  std::string buf(kBlock + 3, '\0');  // one buffer for the whole scan
  std::uint64_t start = 0;            // file offset of buf[0]
  while (start < s.file) {
    const std::uint64_t n = std::min<std::uint64_t>(kBlock + 3, s.file - start);
    in.clear();
    in.seekg(static_cast<std::streamoff>(start));
    in.read(buf.data(), static_cast<std::streamsize>(n));
    if (static_cast<std::uint64_t>(in.gcount()) != n)
      throw InputError(path, "", "cannot be read to its end (file truncated?)");
    const std::string_view block(buf.data(), static_cast<std::size_t>(n));
    for (std::size_t i = block.find("GCOL"); i != std::string_view::npos; i = block.find("GCOL", i + 1))
      walk_collection(walk, s, start + i, path);  // a signature starting at or past kBlock is in the next block
    start += kBlock;
  }
}

void check_vlen_references(hid_t dataset, std::uint64_t n, const std::string& name, const std::string& path) {
  Handle dcpl(H5Dget_create_plist(dataset));
  if (!dcpl || H5Pget_layout(dcpl.id()) != H5D_CONTIGUOUS || H5Pget_nfilters(dcpl.id()) != 0)
    throw InputError(path, "dataset " + name,
                     "variable-length strings are read only from contiguous, unfiltered storage (as aerorom and h5py "
                     "write them)");
  Handle file(H5Iget_file_id(dataset));
  std::string disk(4096, '\0');  // the file libhdf5 reads; `path` only names it in messages
  const ssize_t name_len = file ? H5Fget_name(file.id(), disk.data(), disk.size()) : -1;
  if (name_len <= 0 || static_cast<std::size_t>(name_len) >= disk.size())
    throw InputError(path, "dataset " + name, "file name unreadable");
  disk.resize(static_cast<std::size_t>(name_len));
  const Sizes s = sizes_of(file.id(), path, disk);
  const std::uint64_t entry = 4 + s.addr + 4, offset = H5Dget_offset(dataset);
  if (offset == HADDR_UNDEF || offset > s.file || (s.file - offset) / entry < n)
    throw InputError(path, "dataset " + name, "string storage past the end of the file (file corrupt)");
  std::ifstream in(disk, std::ios::binary);
  const std::string raw = read_bytes(in, offset, n * entry);
  if (raw.size() != n * entry) throw InputError(path, "dataset " + name, "string storage cannot be read");
  std::map<std::uint64_t, Objects> seen;
  const auto* u = reinterpret_cast<const unsigned char*>(raw.data());
  for (std::uint64_t i = 0; i < n; ++i, u += entry) {
    const std::uint64_t len = decode(u, 4), addr = decode(u + 4, s.addr);
    const auto idx = static_cast<unsigned>(decode(u + 4 + s.addr, 4));
    if (addr == 0 && len == 0) continue;  // an empty string
    if (addr > s.file - s.base)
      corrupt(path, addr, fmt::format("string {} of dataset {} points past the file", i, name));
    auto it = seen.find(addr);
    if (it == seen.end()) it = seen.emplace(addr, walk_collection(in, s, s.base + addr, path)).first;
    const Objects& objects = it->second;
    const auto obj = std::lower_bound(objects.begin(), objects.end(), std::pair<unsigned, std::uint64_t>{idx, 0});
    if (obj == objects.end() || obj->first != idx || obj->second != len)
      corrupt(path, s.base + addr,
              fmt::format("string {} of dataset {} refers to object {} of {} bytes, which the collection does not hold",
                          i, name, idx, len));
  }
}

}  // namespace aerorom::h5
