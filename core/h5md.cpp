#include "core/h5md.hpp"

#include <H5Cpp.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <toml++/toml.h>

#include "core/error.hpp"
#include "core/files.hpp"

#ifndef ROUGHGAS_VERSION
#define ROUGHGAS_VERSION "0.0.0"
#endif

namespace roughgas::h5md {

namespace {

// The C++ API's own messages are only "H5Fcreate failed"; the innermost entry of HDF5's error
// stack carries the useful part (errno, "No such file or directory"). That stack is cleared by
// the next API call, and RAII handles closing during unwinding are such calls, so we capture
// it from HDF5's automatic error hook instead of letting the hook print it to stderr.
thread_local std::string first_hdf5_error;

herr_t capture_hdf5_error(hid_t stack, void*) {
  if (!first_hdf5_error.empty()) return 0;  // later failures are consequences of the first
  auto take_innermost = [](unsigned n, const H5E_error2_t* err, void* out) -> herr_t {
    if (n == 0 && err->desc != nullptr) *static_cast<std::string*>(out) = err->desc;
    return 0;
  };
  H5Ewalk2(stack, H5E_WALK_UPWARD, take_innermost, &first_hdf5_error);
  return 0;
}

// Replaces H5::Exception::dontPrint(): nothing is printed either. Called at every entry point
// because the hook is per thread in thread-safe builds, other code may have reset it, and the
// captured message must not be stale.
void quiet_hdf5() {
  H5Eset_auto2(H5E_DEFAULT, capture_hdf5_error, nullptr);
  first_hdf5_error.clear();
}

// A failed write of the file driver says when, where and how much; its errno's text is the reason.
std::string concise(const std::string& hdf5_error) {
  const std::string key = "error message = '";
  const auto start = hdf5_error.find(key);
  if (start == std::string::npos) return hdf5_error;
  const auto end = hdf5_error.find('\'', start + key.size());
  return hdf5_error.substr(0, hdf5_error.find(':')) + ": " +
         hdf5_error.substr(start + key.size(), end - start - key.size());
}

std::string describe(const H5::Exception& e) {
  std::string msg = e.getFuncName().empty() ? e.getDetailMsg() : e.getFuncName() + ": " + e.getDetailMsg();
  if (!first_hdf5_error.empty()) msg += " (" + concise(first_hdf5_error) + ")";
  return msg;
}

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : path) {
    if (c == '/') {
      if (!cur.empty()) parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) parts.push_back(cur);
  return parts;
}

std::string join_path(const std::vector<std::string>& parts, std::size_t count) {
  std::string out;
  for (std::size_t i = 0; i < count; ++i) out += "/" + parts[i];
  return out.empty() ? "/" : out;
}

std::string normalize(const std::string& path) {
  auto parts = split_path(path);
  return join_path(parts, parts.size());
}

// H5Lexists fails (rather than returning false) on a missing intermediate group in some
// HDF5 versions, so walk the path one link at a time.
bool exists(const H5::H5File& f, const std::string& path) {
  auto parts = split_path(path);
  for (std::size_t i = 1; i <= parts.size(); ++i) {
    std::string prefix = join_path(parts, i);
    if (H5Lexists(f.getId(), prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (i < parts.size() && f.childObjType(prefix) != H5O_TYPE_GROUP) return false;
  }
  return true;
}

H5::Group ensure_group(H5::H5File& f, const std::string& path) {
  auto parts = split_path(path);
  for (std::size_t i = 1; i <= parts.size(); ++i) {
    std::string prefix = join_path(parts, i);
    if (H5Lexists(f.getId(), prefix.c_str(), H5P_DEFAULT) <= 0) f.createGroup(prefix);
  }
  return f.openGroup(join_path(parts, parts.size()));
}

// A group whose attributes may exceed 64 KiB (scenario_toml): tracking their creation order
// gives it the version-2 object header that stores attributes densely, which a file of the
// earliest format does not give its groups otherwise.
void create_dense_attribute_group(H5::H5File& f, const std::string& path) {
  if (H5Lexists(f.getId(), path.c_str(), H5P_DEFAULT) > 0) return;
  H5::PropList gcpl(H5Pcreate(H5P_GROUP_CREATE));
  H5Pset_attr_creation_order(gcpl.getId(), H5P_CRT_ORDER_TRACKED);
  H5::Group(H5Gcreate2(f.getId(), path.c_str(), H5P_DEFAULT, gcpl.getId(), H5P_DEFAULT));
}

std::pair<std::string, std::string> split_parent(const std::string& path) {
  auto parts = split_path(path);
  if (parts.empty()) throw std::invalid_argument("h5md: empty object path");
  std::string name = parts.back();
  return {join_path(parts, parts.size() - 1), name};
}

// Fixed-length, null-terminated UTF-8: every HDF5 reader handles it, and h5py returns bytes.
H5::StrType string_type(std::size_t max_len) {
  H5::StrType t(H5::PredType::C_S1, max_len + 1);
  t.setCset(H5T_CSET_UTF8);
  t.setStrpad(H5T_STR_NULLTERM);
  return t;
}

void put_attribute(const H5::H5Object& obj, const std::string& name, const H5::DataType& file_type,
                   const H5::DataSpace& space, const H5::DataType& mem_type, const void* buf) {
  if (obj.attrExists(name)) obj.removeAttr(name);
  H5::Attribute a = obj.createAttribute(name, file_type, space);
  if (space.getSimpleExtentNpoints() > 0) a.write(mem_type, buf);
}

void put_string(const H5::H5Object& obj, const std::string& name, const std::string& value) {
  H5::StrType t = string_type(value.size());
  std::vector<char> buf(value.size() + 1, '\0');
  std::copy(value.begin(), value.end(), buf.begin());
  put_attribute(obj, name, t, H5::DataSpace(H5S_SCALAR), t, buf.data());
}

void put_strings(const H5::H5Object& obj, const std::string& name, const std::vector<std::string>& values) {
  std::size_t len = 0;
  for (const auto& v : values) len = std::max(len, v.size());
  H5::StrType t = string_type(len);
  std::vector<char> buf(values.size() * (len + 1), '\0');
  for (std::size_t i = 0; i < values.size(); ++i)
    std::copy(values[i].begin(), values[i].end(), buf.begin() + static_cast<std::ptrdiff_t>(i * (len + 1)));
  hsize_t n = values.size();
  put_attribute(obj, name, t, H5::DataSpace(1, &n), t, buf.data());
}

template <class T>
void put_array(const H5::H5Object& obj, const std::string& name, const H5::PredType& file_type,
               const H5::PredType& mem_type, const std::vector<T>& values) {
  hsize_t n = values.size();
  put_attribute(obj, name, file_type, H5::DataSpace(1, &n), mem_type, values.data());
}

template <class T>
void put_scalar(const H5::H5Object& obj, const std::string& name, const H5::PredType& file_type,
                const H5::PredType& mem_type, T value) {
  put_attribute(obj, name, file_type, H5::DataSpace(H5S_SCALAR), mem_type, &value);
}

// Attributes live on groups and datasets alike; the caller should not have to know which.
template <class F>
void with_object(H5::H5File& f, const std::string& path, F&& fn) {
  std::string p = normalize(path);
  if (!exists(f, p)) {
    fn(ensure_group(f, p));
    return;
  }
  switch (f.childObjType(p)) {
    case H5O_TYPE_GROUP:
      fn(f.openGroup(p));
      break;
    case H5O_TYPE_DATASET:
      fn(f.openDataSet(p));
      break;
    default:
      throw std::invalid_argument("h5md: '" + p + "' is neither a group nor a dataset");
  }
}

std::vector<hsize_t> shape_of(std::size_t size, const std::vector<std::size_t>& dims) {
  if (dims.empty()) return {static_cast<hsize_t>(size)};
  std::size_t product = 1;
  for (auto d : dims) product *= d;
  if (product != size) throw std::invalid_argument("h5md: dataset shape does not match its data size");
  return {dims.begin(), dims.end()};
}

// Contiguous layout: no extension is ever needed, and zero-sized datasets are allowed.
H5::DataSet create_dataset(H5::H5File& f, const std::string& path, const H5::PredType& file_type,
                           const H5::PredType& mem_type, const void* data, const std::vector<hsize_t>& shape) {
  auto [parent, name] = split_parent(path);
  H5::Group g = ensure_group(f, parent);
  H5::DataSpace space(static_cast<int>(shape.size()), shape.data());
  H5::DataSet ds = g.createDataSet(name, file_type, space);
  if (space.getSimpleExtentNpoints() > 0) ds.write(data, mem_type);
  return ds;
}

// TOML keys may be any string; HDF5 link names may not contain '/' nor be empty or ".".
std::string link_name(const std::string& key) {
  std::string out = key;
  std::replace(out.begin(), out.end(), '/', '_');
  if (out.empty() || out == ".") out = "_" + out;
  return out;
}

std::string toml_text(const toml::node& node) {
  std::ostringstream os;
  node.visit([&](const auto& n) { os << n; });
  return os.str();
}

void put_toml_value(const H5::Group& g, const std::string& key, const toml::node& node) {
  using H5::PredType;
  if (auto s = node.as_string()) {
    put_string(g, key, s->get());
  } else if (auto i = node.as_integer()) {
    put_scalar<std::int64_t>(g, key, PredType::STD_I64LE, PredType::NATIVE_INT64, i->get());
  } else if (auto d = node.as_floating_point()) {
    put_scalar<double>(g, key, PredType::IEEE_F64LE, PredType::NATIVE_DOUBLE, d->get());
  } else if (auto b = node.as_boolean()) {
    put_scalar<std::int8_t>(g, key, PredType::STD_I8LE, PredType::NATIVE_INT8, b->get() ? 1 : 0);
  } else if (auto arr = node.as_array()) {
    if (arr->empty()) {
      put_array<double>(g, key, PredType::IEEE_F64LE, PredType::NATIVE_DOUBLE, {});
    } else if (arr->is_homogeneous(toml::node_type::integer)) {
      std::vector<std::int64_t> v;
      for (const auto& e : *arr) v.push_back(e.as_integer()->get());
      put_array(g, key, PredType::STD_I64LE, PredType::NATIVE_INT64, v);
    } else if (std::all_of(arr->begin(), arr->end(), [](const toml::node& e) { return e.is_number(); })) {
      std::vector<double> v;
      for (const auto& e : *arr) v.push_back(e.value<double>().value());
      put_array(g, key, PredType::IEEE_F64LE, PredType::NATIVE_DOUBLE, v);
    } else if (arr->is_homogeneous(toml::node_type::boolean)) {
      std::vector<std::int8_t> v;
      for (const auto& e : *arr) v.push_back(e.as_boolean()->get() ? 1 : 0);
      put_array(g, key, PredType::STD_I8LE, PredType::NATIVE_INT8, v);
    } else if (arr->is_homogeneous(toml::node_type::string)) {
      std::vector<std::string> v;
      for (const auto& e : *arr) v.push_back(e.as_string()->get());
      put_strings(g, key, v);
    } else {
      // Mixed, nested or arrays of tables have no natural HDF5 attribute type.
      put_string(g, key, toml_text(node));
    }
  } else {
    put_string(g, key, toml_text(node));  // dates and times
  }
}

void put_toml_table(H5::H5File& f, const std::string& path, const toml::table& table) {
  H5::Group g = ensure_group(f, path);
  for (const auto& [k, node] : table) {
    std::string key(k.str());
    if (const auto* sub = node.as_table())
      put_toml_table(f, path + "/" + link_name(key), *sub);
    else
      put_toml_value(g, key, node);
  }
}

}  // namespace

struct Writer::Impl {
  std::unique_ptr<H5::H5File> file_ptr;
  H5::H5File& file() { return *file_ptr; }
  bool open = false;
};

Writer::Writer(std::string final_path, const std::string& author)
    : impl_(std::make_unique<Impl>()), final_path_(std::move(final_path)) {
  check_output("output file", final_path_, OutputKind::file, {});  // fail early, before a long run
  remove_stale_partials(final_path_);
  quiet_hdf5();
  try {
    H5::FileAccPropList fapl;
    // In memory: HDF5 never meets a full disk, whose failed writes crash its close (H5F__close,
    // HDF5 1.10); commit() writes the file's image through write_file. The earliest superblock:
    // the image of a later one keeps the checksum of its in-memory flags and does not open.
    // STRONG: close() really closes the file.
    fapl.setCore(1 << 20, false);
    fapl.setFcloseDegree(H5F_CLOSE_STRONG);
    fapl.setLibverBounds(H5F_LIBVER_EARLIEST, H5F_LIBVER_V18);
    impl_->file_ptr =
        std::make_unique<H5::H5File>(temporary_path(final_path_), H5F_ACC_TRUNC, H5::FileCreatPropList::DEFAULT, fapl);
    impl_->open = true;
  } catch (const H5::Exception& e) {
    throw InputError("cannot create output file '" + final_path_ + "': " + describe(e));
  }
  try {
    H5::Group h5md = impl_->file().createGroup("/h5md");
    put_array<std::int32_t>(h5md, "version", H5::PredType::STD_I32LE, H5::PredType::NATIVE_INT32, {1, 1});
    H5::Group a = h5md.createGroup("author");
    put_string(a, "name", author);
    H5::Group c = h5md.createGroup("creator");
    put_string(c, "name", "roughgas");
    put_string(c, "version", ROUGHGAS_VERSION);
  } catch (const H5::Exception& e) {
    throw InputError("cannot write output file '" + final_path_ + "': " + describe(e));
  }
}

Writer::~Writer() = default;  // without commit(): the file in memory is dropped

namespace {
template <class F>
void guarded(bool open, const std::string& file, const std::string& object, F&& fn) {
  if (!open) throw std::logic_error("h5md::Writer: '" + file + "' is already committed or closed");
  quiet_hdf5();
  try {
    fn();
  } catch (const H5::Exception& e) {
    throw InputError("cannot write '" + object + "' to '" + file + "': " + describe(e));
  }
}
}  // namespace

void Writer::write_observable(const std::string& name, const std::vector<std::int64_t>& step,
                              const std::vector<double>& time, const std::vector<double>& value, std::size_t components,
                              const std::string& unit, const std::string& group) {
  if (components == 0 || step.size() != time.size() || value.size() != step.size() * components)
    throw std::invalid_argument("h5md: observable '" + name + "': inconsistent step/time/value sizes");
  std::string base = group + "/" + name;
  std::vector<std::size_t> dims{step.size()};
  if (components > 1) dims.push_back(components);
  write_dataset(base + "/step", step);
  write_dataset(base + "/time", time, {}, "s");
  write_dataset(base + "/value", value, dims, unit);
}

void Writer::write_particle_series(const std::string& name, const std::vector<std::int64_t>& step,
                                   const std::vector<double>& time, const std::vector<double>& value,
                                   std::size_t particles, const std::string& unit) {
  if (step.size() != time.size() || value.size() != step.size() * particles * 3)
    throw std::invalid_argument("h5md: particle series '" + name + "': inconsistent sizes");
  std::string base = "/particles/all/" + name;
  write_dataset(base + "/step", step);
  write_dataset(base + "/time", time, {}, "s");
  write_dataset(base + "/value", value, {step.size(), particles, 3}, unit);
}

void Writer::write_box(const Eigen::Vector3d& edges, bool periodic) {
  guarded(impl_->open, final_path_, "/particles/all/box", [&] {
    H5::Group box = ensure_group(impl_->file(), "/particles/all/box");
    put_scalar<std::int32_t>(box, "dimension", H5::PredType::STD_I32LE, H5::PredType::NATIVE_INT32, 3);
    std::string b = periodic ? "periodic" : "none";
    put_strings(box, "boundary", {b, b, b});
  });
  write_dataset("/particles/all/box/edges", std::vector<double>{edges.x(), edges.y(), edges.z()}, {}, "m");
}

void Writer::write_parameters(const std::string& toml_text_in) {
  toml::table table;
  try {
    table = toml::parse(toml_text_in);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << "cannot store parameters in '" << final_path_ << "': invalid TOML at line " << e.source().begin.line
        << ", column " << e.source().begin.column << ": " << e.description();
    throw InputError(msg.str());
  }
  guarded(impl_->open, final_path_, "/parameters", [&] {
    create_dense_attribute_group(impl_->file(), "/parameters");
    put_toml_table(impl_->file(), "/parameters", table);
    put_string(impl_->file().openGroup("/parameters"), "scenario_toml", toml_text_in);
  });
}

void Writer::write_dataset(const std::string& path, const std::vector<double>& data,
                           const std::vector<std::size_t>& dims, const std::string& unit) {
  auto shape = shape_of(data.size(), dims);
  guarded(impl_->open, final_path_, path, [&] {
    H5::DataSet ds =
        create_dataset(impl_->file(), path, H5::PredType::IEEE_F64LE, H5::PredType::NATIVE_DOUBLE, data.data(), shape);
    if (!unit.empty()) put_string(ds, "unit", unit);
  });
}

void Writer::write_dataset(const std::string& path, const std::vector<std::int64_t>& data,
                           const std::vector<std::size_t>& dims) {
  auto shape = shape_of(data.size(), dims);
  guarded(impl_->open, final_path_, path, [&] {
    create_dataset(impl_->file(), path, H5::PredType::STD_I64LE, H5::PredType::NATIVE_INT64, data.data(), shape);
  });
}

void Writer::write_string_attribute(const std::string& object_path, const std::string& name, const std::string& value) {
  guarded(impl_->open, final_path_, object_path + "@" + name,
          [&] { with_object(impl_->file(), object_path, [&](const H5::H5Object& o) { put_string(o, name, value); }); });
}

void Writer::write_double_attribute(const std::string& object_path, const std::string& name, double value) {
  guarded(impl_->open, final_path_, object_path + "@" + name, [&] {
    with_object(impl_->file(), object_path, [&](const H5::H5Object& o) {
      put_scalar<double>(o, name, H5::PredType::IEEE_F64LE, H5::PredType::NATIVE_DOUBLE, value);
    });
  });
}

void Writer::commit() {
  if (!impl_->open) throw std::logic_error("h5md::Writer: '" + final_path_ + "' is already committed or closed");
  quiet_hdf5();
  impl_->open = false;
  std::string image;
  try {
    impl_->file().flush(H5F_SCOPE_GLOBAL);  // the image holds what the metadata cache has flushed
    const hid_t id = impl_->file().getId();
    const ssize_t size = H5Fget_file_image(id, nullptr, 0);
    image.resize(static_cast<std::size_t>(std::max<ssize_t>(size, 0)));
    if (size < 0 || H5Fget_file_image(id, image.data(), image.size()) != size)
      throw H5::FileIException("H5Fget_file_image", "the file's image could not be copied");
    impl_->file().close();
  } catch (const H5::Exception& e) {
    throw InputError("cannot finish output file '" + final_path_ + "': " + describe(e));
  }
  write_file(final_path_, image);
}

// ---------------------------------------------------------------------------------------------

namespace {

H5::H5File open_for_reading(const std::string& file_path) {
  quiet_hdf5();
  std::error_code ec;
  if (!std::filesystem::exists(file_path, ec))
    throw InputError("cannot open HDF5 file '" + file_path + "': no such file");
  try {
    return H5::H5File(file_path, H5F_ACC_RDONLY);
  } catch (const H5::Exception& e) {
    throw InputError("cannot open HDF5 file '" + file_path + "': " + describe(e));
  }
}

[[noreturn]] void malformed(const std::string& file_path, const std::string& object, const std::string& what) {
  throw InputError("HDF5 file '" + file_path + "': '" + object + "' " + what);
}

// A dataset's elements are data only where the file stores them: an unwritten one holds the fill
// value, and a small file could declare terabytes of them. Stored bytes expand at most 1032 times
// through a filter (deflate's largest ratio: a 258-byte match in two bits), and not at all without one.
void check_stored(const H5::DataSet& ds, const std::string& file_path, const std::string& path) {
  constexpr hsize_t kLargestExpansion = 1032;
  const H5::DSetCreatPropList dcpl = ds.getCreatePlist();
  const hsize_t stored = ds.getStorageSize();
  const hsize_t allowed = dcpl.getNfilters() > 0 ? kLargestExpansion * stored : stored;
  const hsize_t elements = static_cast<hsize_t>(ds.getSpace().getSimpleExtentNpoints());
  const hsize_t element_size = ds.getDataType().getSize();
  if (elements > allowed / std::max<hsize_t>(element_size, 1))
    malformed(file_path, path,
              "declares " + std::to_string(elements) + " elements of " + std::to_string(element_size) +
                  " bytes, more than the " + std::to_string(stored) + " bytes the file stores for it hold");
}

H5::DataSet open_numeric(const H5::H5File& f, const std::string& file_path, const std::string& path, bool integer,
                         std::vector<hsize_t>& dims) {
  if (!exists(f, path) || f.childObjType(path) != H5O_TYPE_DATASET)
    malformed(file_path, path, "does not exist or is not a dataset");
  H5::DataSet ds = f.openDataSet(path);
  H5T_class_t cls = ds.getTypeClass();
  if (cls != H5T_INTEGER && (integer || cls != H5T_FLOAT))
    malformed(file_path, path, integer ? "is not an integer dataset" : "is not a numeric dataset");
  check_stored(ds, file_path, path);
  H5::DataSpace space = ds.getSpace();
  dims.assign(static_cast<std::size_t>(space.getSimpleExtentNdims()), 0);
  if (!dims.empty()) space.getSimpleExtentDims(dims.data());
  return ds;
}

template <class T>
std::vector<T> read_all(const H5::DataSet& ds, const H5::PredType& mem_type) {
  std::vector<T> out(static_cast<std::size_t>(ds.getSpace().getSimpleExtentNpoints()));
  if (!out.empty()) ds.read(out.data(), mem_type);
  return out;
}

template <class F>
auto reading(const std::string& file_path, const std::string& object, F&& fn) {
  try {
    return fn();
  } catch (const H5::Exception& e) {
    throw InputError("cannot read '" + object + "' from HDF5 file '" + file_path + "': " + describe(e));
  }
}

}  // namespace

Observable read_observable(const std::string& file_path, const std::string& name) {
  H5::H5File f = open_for_reading(file_path);
  std::string base = normalize("/observables/" + name);
  return reading(file_path, base, [&] {
    if (!exists(f, base)) malformed(file_path, base, "does not exist (no observable '" + name + "')");
    std::vector<hsize_t> sd, td, vd;
    H5::DataSet step = open_numeric(f, file_path, base + "/step", true, sd);
    H5::DataSet time = open_numeric(f, file_path, base + "/time", false, td);
    H5::DataSet value = open_numeric(f, file_path, base + "/value", false, vd);
    if (sd.size() != 1) malformed(file_path, base + "/step", "is not one-dimensional");
    if (td.size() != 1 || td[0] != sd[0]) malformed(file_path, base + "/time", "does not have the shape of step");
    if (vd.empty() || vd.size() > 2 || vd[0] != sd[0])
      malformed(file_path, base + "/value", "is not of shape (T) or (T, components) with T = len(step)");
    Observable obs;
    obs.step = read_all<std::int64_t>(step, H5::PredType::NATIVE_INT64);
    obs.time = read_all<double>(time, H5::PredType::NATIVE_DOUBLE);
    obs.value = read_all<double>(value, H5::PredType::NATIVE_DOUBLE);
    obs.components = vd.size() == 2 ? static_cast<std::size_t>(vd[1]) : 1;
    return obs;
  });
}

std::vector<double> read_double_dataset(const std::string& file_path, const std::string& path,
                                        std::vector<std::size_t>* dims) {
  H5::H5File f = open_for_reading(file_path);
  std::string p = normalize(path);
  return reading(file_path, p, [&] {
    std::vector<hsize_t> d;
    H5::DataSet ds = open_numeric(f, file_path, p, false, d);
    if (dims != nullptr) dims->assign(d.begin(), d.end());
    return read_all<double>(ds, H5::PredType::NATIVE_DOUBLE);
  });
}

std::vector<std::int64_t> read_integer_dataset(const std::string& file_path, const std::string& path) {
  H5::H5File f = open_for_reading(file_path);
  std::string p = normalize(path);
  return reading(file_path, p, [&] {
    std::vector<hsize_t> d;
    return read_all<std::int64_t>(open_numeric(f, file_path, p, true, d), H5::PredType::NATIVE_INT64);
  });
}

std::string read_string_attribute(const std::string& file_path, const std::string& object_path,
                                  const std::string& name) {
  H5::H5File f = open_for_reading(file_path);
  std::string p = normalize(object_path);
  std::string object = p + "@" + name;
  return reading(file_path, object, [&] {
    if (!exists(f, p)) malformed(file_path, p, "does not exist");
    if (H5Aexists_by_name(f.getId(), p.c_str(), name.c_str(), H5P_DEFAULT) <= 0)
      malformed(file_path, p, "has no attribute '" + name + "'");
    H5::Attribute a = f.childObjType(p) == H5O_TYPE_DATASET ? f.openDataSet(p).openAttribute(name)
                                                            : f.openGroup(p).openAttribute(name);
    if (a.getTypeClass() != H5T_STRING) malformed(file_path, object, "is not a string attribute");
    if (a.getSpace().getSimpleExtentNpoints() != 1) malformed(file_path, object, "is not a scalar");
    std::string out;
    a.read(a.getStrType(), out);
    while (!out.empty() && out.back() == '\0') out.pop_back();
    return out;
  });
}

bool has_object(const std::string& file_path, const std::string& path) {
  H5::H5File f = open_for_reading(file_path);
  const std::string p = normalize(path);
  return reading(file_path, p, [&] { return exists(f, p); });
}

}  // namespace roughgas::h5md
