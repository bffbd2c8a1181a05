#pragma once
/// @file
/// A reader of MATLAB level-5 MAT-files (MathWorks, "MAT-File Format", R2021b, ch. 1), enough for the
/// Qualisys exports of the Tyrex walks (docs/phone-formats.md, "The Tyrex walks"): a 128-byte header (text, subsystem
/// offset, version 0x0100, endian indicator "IM" = little-endian), then data elements, each an 8-byte tag
/// (type, byte count) or a 4-byte "small element" tag (count in the upper half), padded to 8 bytes.
/// Supported: miMATRIX of the numeric classes (data of any numeric type, read as double), mxCHAR (UTF-8,
/// UTF-16 or UINT16 code units, ASCII kept), mxSTRUCT (nested, any size) and mxCELL. Not supported, and
/// reported as such: compressed elements (miCOMPRESSED, written by MATLAB's default -v7: they need zlib),
/// big-endian files, sparse and object arrays, complex data (the imaginary part is skipped).
/// Every offset and length is checked against the file: a truncated or corrupt file is an error naming the
/// byte offset, never a crash. Platform layer: allocates (the tree), never throws.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace irbnav::platform::phone {

struct MatNode {
  enum class Kind : std::uint8_t { kNumeric, kChar, kStruct, kCell } kind = Kind::kNumeric;
  std::string name;                 ///< Variable or field name.
  std::vector<std::int32_t> dims;   ///< MATLAB dimensions, column-major data.
  std::vector<double> data;         ///< kNumeric: the real part, column-major.
  std::string text;                 ///< kChar.
  /// kStruct: the fields of element 0 (then of element 1, ...), each named; kCell: the cells.
  std::vector<std::unique_ptr<MatNode>> children;
  std::size_t elements() const;
  /// kStruct: the field `name` of element 0, or nullptr.
  const MatNode* field(const std::string& name) const;
};

/// Reads the file's top-level variables. False with `error` ("<file>: byte <offset>: ..."). The file is read
/// once, whole (at most kMatMaxBytes), so a pipe works too.
bool readMatV5(const std::string& path, std::vector<std::unique_ptr<MatNode>>& out, std::string& error);
/// The same from the file's bytes in memory; `name` names them in errors.
bool readMatV5Bytes(const std::vector<std::uint8_t>& bytes, const std::string& name,
                    std::vector<std::unique_ptr<MatNode>>& out, std::string& error);
/// The largest MAT-file read: 1 GiB (the Tyrex walks' are 1-6 MB).
inline constexpr std::uint64_t kMatMaxBytes = std::uint64_t{1} << 30;

}  // namespace irbnav::platform::phone
