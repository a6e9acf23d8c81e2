// Two run.h5 files compared object by object: every dataset's bytes and every attribute (the
// same comparison as test_resume.cpp's, for the fault tests).
#pragma once

#include <hdf5.h>

#include <string>
#include <vector>

namespace depostress::testing {

namespace h5_compare_detail {

inline herr_t collect(hid_t, const char* name, const H5O_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}

inline std::string bytes_of(hid_t type_owner, bool dataset) {
  const hid_t ftype = dataset ? H5Dget_type(type_owner) : H5Aget_type(type_owner);
  const hid_t mtype = H5Tget_native_type(ftype, H5T_DIR_ASCEND);
  const hid_t space = dataset ? H5Dget_space(type_owner) : H5Aget_space(type_owner);
  std::string bytes(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)) * H5Tget_size(mtype), '\0');
  if (!bytes.empty()) {
    if (dataset) H5Dread(type_owner, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data());
    else H5Aread(type_owner, mtype, bytes.data());
  }
  H5Sclose(space), H5Tclose(mtype), H5Tclose(ftype);
  return bytes;
}

struct AttrWalk {
  hid_t other;
  std::string where;
  std::vector<std::string>* differences;
};
inline herr_t compare_attribute(hid_t object, const char* name, const H5A_info_t*, void* data) {
  auto* w = static_cast<AttrWalk*>(data);
  if (H5Aexists(w->other, name) <= 0) {
    w->differences->push_back(w->where + " @" + name + ": missing");
    return 0;
  }
  const hid_t a = H5Aopen(object, name, H5P_DEFAULT), b = H5Aopen(w->other, name, H5P_DEFAULT);
  if (bytes_of(a, false) != bytes_of(b, false)) w->differences->push_back(w->where + " @" + name + ": differs");
  H5Aclose(a), H5Aclose(b);
  return 0;
}

}  // namespace h5_compare_detail

// Differences between two run.h5 files (empty: identical).
inline std::vector<std::string> compare_run_files(const std::string& pa, const std::string& pb) {
  using namespace h5_compare_detail;
  std::vector<std::string> diff;
  const hid_t fa = H5Fopen(pa.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), fb = H5Fopen(pb.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (fa < 0 || fb < 0) {
    if (fa >= 0) H5Fclose(fa);
    if (fb >= 0) H5Fclose(fb);
    return {"cannot open " + pa + " or " + pb};
  }
  std::vector<std::string> na, nb;
  H5Ovisit2(fa, H5_INDEX_NAME, H5_ITER_INC, collect, &na, H5O_INFO_BASIC);
  H5Ovisit2(fb, H5_INDEX_NAME, H5_ITER_INC, collect, &nb, H5O_INFO_BASIC);
  if (na != nb) diff.push_back("the files hold different objects (" + std::to_string(na.size()) + " vs " + std::to_string(nb.size()) + ")");
  for (const std::string& n : na) {
    if (H5Oexists_by_name(fb, n.c_str(), H5P_DEFAULT) <= 0) continue;
    const hid_t oa = H5Oopen(fa, n.c_str(), H5P_DEFAULT), ob = H5Oopen(fb, n.c_str(), H5P_DEFAULT);
    H5O_info_t ia;
    H5Oget_info2(oa, &ia, H5O_INFO_BASIC | H5O_INFO_NUM_ATTRS);
    if (ia.type == H5O_TYPE_DATASET && bytes_of(oa, true) != bytes_of(ob, true)) diff.push_back(n + ": differs");
    AttrWalk w{ob, n, &diff};
    H5Aiterate2(oa, H5_INDEX_NAME, H5_ITER_INC, nullptr, compare_attribute, &w);
    H5Oclose(oa), H5Oclose(ob);
  }
  H5Fclose(fa), H5Fclose(fb);
  return diff;
}

}  // namespace depostress::testing
