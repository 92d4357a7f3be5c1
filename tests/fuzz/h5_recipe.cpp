#include "tests/fuzz/h5_recipe.hpp"

#include <hdf5.h>

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <vector>

namespace roughgas::fuzz {

namespace {

// An HDF5 identifier, closed when it goes out of scope; negative when the call that made it failed.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

// The words of a line, one at a time, and the text after them.
class Words {
 public:
  explicit Words(std::string_view line) : rest_(line) {}
  std::string_view next() {
    const std::size_t start = std::min(rest_.find_first_not_of(" \t"), rest_.size());
    rest_.remove_prefix(start);
    const std::size_t end = std::min(rest_.find_first_of(" \t"), rest_.size());
    const std::string_view word = rest_.substr(0, end);
    rest_.remove_prefix(end);
    return word;
  }
  std::vector<std::string_view> all() {
    std::vector<std::string_view> out;
    for (std::string_view w = next(); !w.empty(); w = next()) out.push_back(w);
    return out;
  }
  // The rest of the line after one separator, "\n" and "\\" unescaped.
  std::string text() {
    std::string_view raw = rest_.empty() ? rest_ : rest_.substr(1);
    std::string out;
    for (std::size_t i = 0; i < raw.size(); ++i) {
      if (raw[i] == '\\' && i + 1 < raw.size() && (raw[i + 1] == 'n' || raw[i + 1] == '\\')) {
        out += raw[++i] == 'n' ? '\n' : '\\';
      } else {
        out += raw[i];
      }
    }
    return out;
  }

 private:
  std::string_view rest_;
};

// The elements of a numeric dataset or attribute: the words parsed as T (0 where one does not
// read as T), repeated to `count` elements, as bytes.
template <class T>
std::vector<unsigned char> elements(const std::vector<std::string_view>& words, std::size_t count) {
  std::vector<T> parsed;
  for (std::string_view w : words) {
    T x{};
    std::from_chars(w.data(), w.data() + w.size(), x);
    parsed.push_back(x);
  }
  if (parsed.empty()) parsed.push_back(T{});
  std::vector<unsigned char> out(count * sizeof(T));
  for (std::size_t i = 0; i < count; ++i)
    std::memcpy(out.data() + i * sizeof(T), &parsed[i % parsed.size()], sizeof(T));
  return out;
}

struct NumericType {
  std::string_view name;
  hid_t file;
  hid_t memory;
  std::vector<unsigned char> (*elements)(const std::vector<std::string_view>&, std::size_t);
};

std::optional<NumericType> numeric_type(std::string_view name) {
  const NumericType types[] = {
      {"f64", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &elements<double>},
      {"f32", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, &elements<float>},
      {"i64", H5T_STD_I64LE, H5T_NATIVE_INT64, &elements<std::int64_t>},
      {"i32", H5T_STD_I32LE, H5T_NATIVE_INT32, &elements<std::int32_t>},
      {"i8", H5T_STD_I8LE, H5T_NATIVE_INT8, &elements<std::int8_t>},
      {"u64", H5T_STD_U64LE, H5T_NATIVE_UINT64, &elements<std::uint64_t>},
      {"u8", H5T_STD_U8LE, H5T_NATIVE_UINT8, &elements<std::uint8_t>},
  };
  for (const NumericType& t : types)
    if (t.name == name) return t;
  return std::nullopt;
}

// A dataspace from its SHAPE word, and its number of elements; none for a malformed shape or
// one of more elements than an hsize_t count of doubles holds.
struct Shape {
  std::vector<hsize_t> dims;
  bool scalar = false;
  bool null = false;
  std::size_t count = 0;
};

std::optional<Shape> read_shape(std::string_view word) {
  Shape s;
  if (word == "-") {
    s.scalar = true;
    s.count = 1;
    return s;
  }
  if (word == "null") {
    s.null = true;
    return s;
  }
  constexpr std::size_t kMaxRank = 8;
  constexpr hsize_t kMaxCount = hsize_t{1} << 58;
  hsize_t count = 1;
  for (std::size_t start = 0; start <= word.size() && s.dims.size() < kMaxRank;) {
    const std::size_t end = std::min(word.find('x', start), word.size());
    hsize_t d = 0;
    const auto [last, error] = std::from_chars(word.data() + start, word.data() + end, d);
    if (error != std::errc() || last != word.data() + end) return std::nullopt;
    if (d != 0 && count > kMaxCount / d) return std::nullopt;
    count *= d;
    s.dims.push_back(d);
    start = end + 1;
  }
  if (s.dims.empty()) return std::nullopt;
  s.count = static_cast<std::size_t>(count);
  return s;
}

hid_t make_space(const Shape& s) {
  if (s.scalar) return H5Screate(H5S_SCALAR);
  if (s.null) return H5Screate(H5S_NULL);
  return H5Screate_simple(static_cast<int>(s.dims.size()), s.dims.data(), nullptr);
}

// Link creation that makes the missing groups on the way.
hid_t intermediate_groups() {
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  return lcpl;
}

// A fixed-length (size: the text and its terminating null) or variable-length string type.
hid_t string_type(const std::string& text, bool variable) {
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, variable ? H5T_VARIABLE : text.size() + 1);
  return t;
}

void add_dataset(hid_t file, Words& words) {
  const std::string path(words.next());
  const std::string_view type_name = words.next();
  Handle lcpl(intermediate_groups(), H5Pclose);
  if (type_name == "str") {
    const std::string text = words.text();
    Handle type(string_type(text, false), H5Tclose);
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle ds(H5Dcreate2(file, path.c_str(), type.get(), space.get(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
    if (ds.ok()) H5Dwrite(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, text.c_str());
    return;
  }
  const std::optional<NumericType> type = numeric_type(type_name);
  const std::optional<Shape> shape = read_shape(words.next());
  if (!type || !shape) return;
  Handle space(make_space(*shape), H5Sclose);
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  const bool written = shape->count <= kMaxWrittenElements;
  if (!written) {  // chunks of at most 2^16 elements, the last dimensions first
    std::vector<hsize_t> chunk(shape->dims.size());
    hsize_t room = hsize_t{1} << 16;
    for (std::size_t k = chunk.size(); k-- > 0;) {
      chunk[k] = std::min(shape->dims[k], room);
      room /= chunk[k];
    }
    H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data());
  }
  Handle ds(H5Dcreate2(file, path.c_str(), type->file, space.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT), H5Dclose);
  if (!ds.ok() || !written || shape->count == 0) return;
  const std::vector<unsigned char> data = type->elements(words.all(), shape->count);
  H5Dwrite(ds.get(), type->memory, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
}

// The group or dataset at `path`, a new group where there is none.
hid_t open_or_make(hid_t file, const std::string& path) {
  if (H5Lexists(file, path.c_str(), H5P_DEFAULT) > 0 || path == "/") return H5Oopen(file, path.c_str(), H5P_DEFAULT);
  Handle lcpl(intermediate_groups(), H5Pclose);
  return H5Gcreate2(file, path.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT);
}

void add_attribute(hid_t file, Words& words) {
  const std::string path(words.next());
  const std::string name(words.next());
  const std::string_view type_name = words.next();
  if (name.empty()) return;
  Handle object(open_or_make(file, path), H5Oclose);
  if (!object.ok()) return;
  if (type_name == "str" || type_name == "vstr") {
    const std::string text = words.text();
    const bool variable = type_name == "vstr";
    Handle type(string_type(text, variable), H5Tclose);
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle a(H5Acreate2(object.get(), name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    const char* c = text.c_str();
    if (a.ok()) H5Awrite(a.get(), type.get(), variable ? static_cast<const void*>(&c) : c);
    return;
  }
  // An object header holds 64 KiB of attributes.
  constexpr std::size_t kMaxAttributeElements = 4096;
  const std::optional<NumericType> type = numeric_type(type_name);
  const std::optional<Shape> shape = read_shape(words.next());
  if (!type || !shape || shape->count > kMaxAttributeElements) return;
  Handle space(make_space(*shape), H5Sclose);
  Handle a(H5Acreate2(object.get(), name.c_str(), type->file, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.ok() || shape->count == 0) return;
  const std::vector<unsigned char> data = type->elements(words.all(), shape->count);
  H5Awrite(a.get(), type->memory, data.data());
}

void add_line(hid_t file, std::string_view line) {
  Words words(line);
  const std::string_view kind = words.next();
  if (kind == "d") {
    add_dataset(file, words);
  } else if (kind == "a") {
    add_attribute(file, words);
  } else if (kind == "g" || kind == "l") {
    const std::string path(words.next());
    const std::string target(words.next());
    Handle lcpl(intermediate_groups(), H5Pclose);
    if (kind == "g")
      H5Gclose(H5Gcreate2(file, path.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT));
    else
      H5Lcreate_soft(target.c_str(), file, path.c_str(), lcpl.get(), H5P_DEFAULT);
  }
}

}  // namespace

void write_h5_recipe(std::string_view recipe, const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
  if (!file.ok()) throw std::runtime_error("write_h5_recipe: cannot create '" + path + "'");
  for (std::size_t start = 0; start < recipe.size();) {
    const std::size_t end = std::min(recipe.find('\n', start), recipe.size());
    std::string_view line = recipe.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    add_line(file.get(), line);
    start = end + 1;
  }
}

}  // namespace roughgas::fuzz
