#include "irbnav/platform/phone/mat_v5_reader.hpp"

#include <cstring>

#include "irbnav/platform/posix/input_file.hpp"

namespace irbnav::platform::phone {

namespace {

// Data types (MAT-File Format, Table 1-1) and array classes (Table 1-3).
enum : std::uint32_t {
  kMiInt8 = 1, kMiUint8 = 2, kMiInt16 = 3, kMiUint16 = 4, kMiInt32 = 5, kMiUint32 = 6, kMiSingle = 7,
  kMiDouble = 9, kMiInt64 = 12, kMiUint64 = 13, kMiMatrix = 14, kMiCompressed = 15, kMiUtf8 = 16,
  kMiUtf16 = 17, kMiUtf32 = 18,
};
enum : std::uint8_t { kMxCell = 1, kMxStruct = 2, kMxObject = 3, kMxChar = 4, kMxSparse = 5, kMxDouble = 6,
                      kMxUint64 = 15 };

struct Element {
  std::uint32_t type = 0;
  std::size_t data = 0, size = 0, next = 0;  // offsets into the file
};

class Parser {
 public:
  Parser(const std::vector<std::uint8_t>& b, std::string path) : b_(b), path_(std::move(path)) {}

  bool element(std::size_t at, std::size_t end, Element& e) {
    if (at + 8 > end) return fail(at, "a data element's tag runs past the end of its container");
    const std::uint32_t first = u32(at);
    if ((first >> 16) != 0) {  // small element: type and count in 4 bytes, data in the next 4
      e.type = first & 0xFFFF;
      e.size = first >> 16;
      e.data = at + 4;
      e.next = at + 8;
      if (e.size > 4) return fail(at, "a small data element longer than 4 bytes");
      return true;
    }
    e.type = first;
    e.size = u32(at + 4);
    e.data = at + 8;
    if (e.size > end - e.data) return fail(at, "a data element runs past the end of the file (truncated?)");
    e.next = e.data + ((e.size + 7) / 8) * 8;
    if (e.next > end) e.next = end;  // the last element of a file may lack its padding
    return true;
  }

  bool matrix(const Element& m, std::string default_name, std::unique_ptr<MatNode>& out) {
    if (m.type == kMiCompressed) {
      return fail(m.data - 8, "compressed data (MATLAB -v7): not supported without zlib; save with -v6 or use "
                              "the derived CSV");
    }
    if (m.type != kMiMatrix) return fail(m.data - 8, "expected an miMATRIX element, found type " + std::to_string(m.type));
    const std::size_t end = m.data + m.size;
    auto node = std::make_unique<MatNode>();
    Element flags, dims, name;
    if (!element(m.data, end, flags) || !element(flags.next, end, dims) || !element(dims.next, end, name)) return false;
    if (flags.type != kMiUint32 || flags.size != 8) return fail(flags.data, "expected the array flags");
    const std::uint8_t cls = b_[flags.data];
    const bool complex = (b_[flags.data + 1] & 0x08) != 0;
    if (dims.type != kMiInt32 || dims.size % 4 != 0 || dims.size == 0) return fail(dims.data, "expected the dimensions");
    for (std::size_t i = 0; i < dims.size; i += 4) {
      const auto d = static_cast<std::int32_t>(u32(dims.data + i));
      if (d < 0) return fail(dims.data + i, "a negative dimension");
      node->dims.push_back(d);
    }
    node->name.assign(reinterpret_cast<const char*>(&b_[name.data]), name.size);
    if (node->name.empty()) node->name = std::move(default_name);
    const std::size_t n = node->elements();
    std::size_t at = name.next;
    if (cls == kMxStruct) {
      node->kind = MatNode::Kind::kStruct;
      Element len, names;
      if (!element(at, end, len) || !element(len.next, end, names)) return false;
      const std::uint32_t l = u32(len.data);
      if (l == 0 || names.size % l != 0) return fail(len.data, "bad field name length");
      std::vector<std::string> fields;
      for (std::size_t i = 0; i < names.size; i += l) {
        const char* s = reinterpret_cast<const char*>(&b_[names.data + i]);
        fields.emplace_back(s, strnlen(s, l));
      }
      at = names.next;
      for (std::size_t k = 0; k < n; ++k) {
        for (const std::string& f : fields) {
          Element child;
          std::unique_ptr<MatNode> c;
          if (!element(at, end, child) || !matrix(child, f, c)) return false;
          c->name = f;
          node->children.push_back(std::move(c));
          at = child.next;
        }
      }
    } else if (cls == kMxCell) {
      node->kind = MatNode::Kind::kCell;
      for (std::size_t k = 0; k < n; ++k) {
        Element child;
        std::unique_ptr<MatNode> c;
        if (!element(at, end, child) || !matrix(child, "", c)) return false;
        node->children.push_back(std::move(c));
        at = child.next;
      }
    } else if (cls == kMxChar) {
      node->kind = MatNode::Kind::kChar;
      Element d;
      if (n > 0 && !element(at, end, d)) return false;
      if (n > 0) {
        const std::size_t w = width(d.type);
        if (w == 0 || d.type == kMiSingle || d.type == kMiDouble) return fail(d.data, "unsupported character data");
        for (std::size_t i = 0; i + w <= d.size; i += w) {
          const std::uint64_t c = w == 1 ? b_[d.data + i] : (w == 2 ? u16(d.data + i) : u32(d.data + i));
          node->text.push_back(c < 0x80 ? static_cast<char>(c) : '?');
        }
      }
    } else if (cls >= kMxDouble && cls <= kMxUint64) {
      node->kind = MatNode::Kind::kNumeric;
      Element d;
      if (n > 0) {
        if (!element(at, end, d)) return false;
        const std::size_t w = width(d.type);
        if (w == 0) return fail(d.data, "unsupported numeric data type " + std::to_string(d.type));
        if (d.size != n * w) return fail(d.data, "the data does not match the dimensions");
        node->data.resize(n);
        for (std::size_t i = 0; i < n; ++i) node->data[i] = number(d.type, d.data + i * w);
        (void)complex;  // an imaginary part would follow; the real part is what is read
      }
    } else {
      return fail(m.data, "unsupported array class " + std::to_string(cls) + " (sparse or object)");
    }
    out = std::move(node);
    return true;
  }

  const std::string& error() const { return error_; }
  bool fail(std::size_t at, const std::string& what) {
    error_ = path_ + ": byte " + std::to_string(at) + ": " + what;
    return false;
  }

 private:
  std::uint16_t u16(std::size_t at) const { return static_cast<std::uint16_t>(b_[at] | (b_[at + 1] << 8)); }
  std::uint32_t u32(std::size_t at) const {
    return static_cast<std::uint32_t>(b_[at]) | (static_cast<std::uint32_t>(b_[at + 1]) << 8) |
           (static_cast<std::uint32_t>(b_[at + 2]) << 16) | (static_cast<std::uint32_t>(b_[at + 3]) << 24);
  }
  static std::size_t width(std::uint32_t t) {
    switch (t) {
      case kMiInt8: case kMiUint8: case kMiUtf8: return 1;
      case kMiInt16: case kMiUint16: case kMiUtf16: return 2;
      case kMiInt32: case kMiUint32: case kMiSingle: case kMiUtf32: return 4;
      case kMiDouble: case kMiInt64: case kMiUint64: return 8;
      default: return 0;
    }
  }
  double number(std::uint32_t t, std::size_t at) const {
    switch (t) {
      case kMiInt8: return static_cast<std::int8_t>(b_[at]);
      case kMiUint8: return b_[at];
      case kMiInt16: return static_cast<std::int16_t>(u16(at));
      case kMiUint16: return u16(at);
      case kMiInt32: return static_cast<std::int32_t>(u32(at));
      case kMiUint32: return u32(at);
      case kMiSingle: {
        const std::uint32_t v = u32(at);
        float f;
        std::memcpy(&f, &v, 4);
        return f;
      }
      default: {
        const std::uint64_t v = static_cast<std::uint64_t>(u32(at)) | (static_cast<std::uint64_t>(u32(at + 4)) << 32);
        if (t == kMiInt64) return static_cast<double>(static_cast<std::int64_t>(v));
        if (t == kMiUint64) return static_cast<double>(v);
        double d;
        std::memcpy(&d, &v, 8);
        return d;
      }
    }
  }

  const std::vector<std::uint8_t>& b_;
  std::string path_, error_;
};

}  // namespace

std::size_t MatNode::elements() const {
  if (dims.empty()) return 0;
  std::size_t n = 1;
  for (std::int32_t d : dims) n *= static_cast<std::size_t>(d);
  return n;
}

const MatNode* MatNode::field(const std::string& field_name) const {
  for (const auto& c : children) {
    if (c->name == field_name) return c.get();
  }
  return nullptr;
}

bool readMatV5(const std::string& path, std::vector<std::unique_ptr<MatNode>>& out, std::string& error) {
  posix::InputFile in;
  std::vector<std::uint8_t> b;
  if (!in.open(path, error) || !in.readAll(b, kMatMaxBytes, error)) return false;
  return readMatV5Bytes(b, path, out, error);
}

bool readMatV5Bytes(const std::vector<std::uint8_t>& b, const std::string& path,
                    std::vector<std::unique_ptr<MatNode>>& out, std::string& error) {
  // The header's text is free (MATLAB writes "MATLAB 5.0 MAT-file", Qualisys "QTM_ver ..."): the version
  // (0x0100) and the endian indicator are what identify the format, as other readers check them.
  if (b.size() < 128) {
    error = path + ": not a MATLAB level-5 MAT-file (shorter than its 128-byte header)";
    return false;
  }
  if (b[126] == 'M' && b[127] == 'I') {
    error = path + ": a big-endian MAT-file: not supported";
    return false;
  }
  if (b[126] != 'I' || b[127] != 'M' || b[124] != 0x00 || b[125] != 0x01) {
    error = path + ": not a MATLAB level-5 MAT-file (bytes 124-127 are not version 0x0100 and 'IM')";
    return false;
  }
  Parser p(b, path);
  out.clear();
  for (std::size_t at = 128; at < b.size();) {
    Element e;
    std::unique_ptr<MatNode> node;
    if (!p.element(at, b.size(), e) || !p.matrix(e, "", node)) {
      error = p.error();
      return false;
    }
    out.push_back(std::move(node));
    at = e.next;
  }
  if (out.empty()) {
    error = path + ": no variable in the file";
    return false;
  }
  return true;
}

}  // namespace irbnav::platform::phone
