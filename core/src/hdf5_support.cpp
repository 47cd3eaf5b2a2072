#include "granflow/hdf5_support.hpp"

namespace granflow::h5 {

namespace {

herr_t innermost(unsigned, const H5E_error2_t* e, void* data) {
  auto* out = static_cast<std::string*>(data);
  if (out->empty() && e->desc && *e->desc) *out = e->desc;  // the first one walked upward is the innermost
  return 0;
}

}  // namespace

std::string reason() {
  std::string desc;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost, &desc);
  H5Eclear2(H5E_DEFAULT);
  // System errors read "... errno = 27, error message = 'File too large', ...".
  const std::string key = "error message = '";
  if (auto p = desc.find(key); p != std::string::npos) {
    auto q = desc.find('\'', p + key.size());
    return desc.substr(p + key.size(), q == std::string::npos ? std::string::npos : q - p - key.size());
  }
  return desc.empty() ? "unknown HDF5 error" : desc;
}

void quiet() {
  static const bool once = [] {
    H5dont_atexit();  // fails (harmlessly) when HDF5 had started already
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)once;
}

Id string_type() {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return Id(t, H5Tclose);
}

}  // namespace granflow::h5
