#include "app/bridge/ros2/raw_cdr_type.hpp"

#include <dds/ddsi/ddsi_serdata.h>
#include <dds/ddsi/ddsi_sertype.h>
#include <dds/ddsi/q_radmin.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>

namespace robot::bridge::ros2 {

namespace {

// The serialized form, header included, padded with zeros to a multiple of 4: Cyclone may ask for
// the bytes up to the next multiple of 4 past the size (ddsi_serdata_to_ser_t).
struct RawSerdata {
  ddsi_serdata c;
  std::uint32_t size;
  unsigned char* bytes;
};

struct RawSertype {
  ddsi_sertype c;
};

constexpr unsigned char kEmptyHeader[4] = {0x00, 0x01, 0x00, 0x00};  // CDR_LE, no payload: a key-only sample

extern const ddsi_serdata_ops kSerdataOps;

RawSerdata* new_serdata(const ddsi_sertype* type, ddsi_serdata_kind kind, std::size_t size) {
  auto* d = new (std::nothrow) RawSerdata;
  if (!d) return nullptr;
  ddsi_serdata_init(&d->c, type, kind);
  d->c.hash = type->serdata_basehash;  // keyless: every sample is the one instance
  const std::size_t padded = (size + 3) & ~std::size_t{3};
  d->bytes = static_cast<unsigned char*>(std::calloc(padded ? padded : 4, 1));
  if (!d->bytes) {
    delete d;
    return nullptr;
  }
  d->size = static_cast<std::uint32_t>(size);
  return d;
}

RawSerdata* empty_key(const ddsi_sertype* type) {
  RawSerdata* d = new_serdata(type, SDK_KEY, sizeof kEmptyHeader);
  if (d) std::memcpy(d->bytes, kEmptyHeader, sizeof kEmptyHeader);
  return d;
}

bool eqkey(const ddsi_serdata*, const ddsi_serdata*) { return true; }
std::uint32_t get_size(const ddsi_serdata* d) { return reinterpret_cast<const RawSerdata*>(d)->size; }

ddsi_serdata* from_ser(const ddsi_sertype* type, ddsi_serdata_kind kind, const nn_rdata* fragchain, std::size_t size) {
  if (size > UINT32_MAX) return nullptr;
  RawSerdata* d = new_serdata(type, kind, size);
  if (!d) return nullptr;
  // Fragments may overlap: copy only what each one adds (as rmw_cyclonedds does).
  std::size_t off = 0;
  for (; fragchain; fragchain = fragchain->nextfrag) {
    if (fragchain->maxp1 <= off) continue;
    const unsigned char* payload = NN_RMSG_PAYLOADOFF(fragchain->rmsg, NN_RDATA_PAYLOAD_OFF(fragchain));
    const std::size_t end = fragchain->maxp1 < size ? fragchain->maxp1 : size;
    if (end > off) std::memcpy(d->bytes + off, payload + off - fragchain->min, end - off);
    off = fragchain->maxp1;
  }
  return &d->c;
}

ddsi_serdata* from_ser_iov(const ddsi_sertype* type, ddsi_serdata_kind kind, ddsrt_msg_iovlen_t niov, const ddsrt_iovec_t* iov,
                           std::size_t size) {
  if (size > UINT32_MAX) return nullptr;
  RawSerdata* d = new_serdata(type, kind, size);
  if (!d) return nullptr;
  std::size_t off = 0;
  for (ddsrt_msg_iovlen_t i = 0; i < niov && off < size; ++i) {
    const std::size_t n = iov[i].iov_len < size - off ? iov[i].iov_len : size - off;
    std::memcpy(d->bytes + off, iov[i].iov_base, n);
    off += n;
  }
  return &d->c;
}

ddsi_serdata* from_keyhash(const ddsi_sertype* type, const ddsi_keyhash*) {
  RawSerdata* k = empty_key(type);  // keyless: every keyhash names the one instance
  return k ? &k->c : nullptr;
}

ddsi_serdata* from_sample(const ddsi_sertype* type, ddsi_serdata_kind kind, const void* sample) {
  if (kind != SDK_DATA) {
    RawSerdata* k = empty_key(type);
    return k ? &k->c : nullptr;
  }
  const auto* s = static_cast<const RawCdrSample*>(sample);
  RawSerdata* d = new_serdata(type, kind, s->size);
  if (!d) return nullptr;
  if (s->size) std::memcpy(d->bytes, s->data, s->size);
  return &d->c;
}

void to_ser(const ddsi_serdata* d, std::size_t off, std::size_t sz, void* buf) {
  std::memcpy(buf, reinterpret_cast<const RawSerdata*>(d)->bytes + off, sz);
}

ddsi_serdata* to_ser_ref(const ddsi_serdata* d, std::size_t off, std::size_t sz, ddsrt_iovec_t* ref) {
  ref->iov_base = reinterpret_cast<const RawSerdata*>(d)->bytes + off;
  ref->iov_len = static_cast<ddsrt_iov_len_t>(sz);
  return ddsi_serdata_ref(d);
}

void to_ser_unref(ddsi_serdata* d, const ddsrt_iovec_t*) { ddsi_serdata_unref(d); }

bool to_sample(const ddsi_serdata* d, void* sample, void**, void*) {
  // The sample points into the serdata, which the reader keeps until the sample is returned.
  const auto* r = reinterpret_cast<const RawSerdata*>(d);
  auto* s = static_cast<RawCdrSample*>(sample);
  s->data = r->bytes;
  s->size = r->size;
  return true;
}

ddsi_serdata* to_untyped(const ddsi_serdata* d) {
  // The instance map keeps this one: a key-only copy rather than a reference to the whole message.
  RawSerdata* k = empty_key(d->type);
  if (!k) return nullptr;
  k->c.type = nullptr;
  return &k->c;
}

bool untyped_to_sample(const ddsi_sertype*, const ddsi_serdata*, void* sample, void**, void*) {
  auto* s = static_cast<RawCdrSample*>(sample);
  s->data = nullptr;
  s->size = 0;
  return true;
}

void free_serdata(ddsi_serdata* d) {
  auto* r = reinterpret_cast<RawSerdata*>(d);
  std::free(r->bytes);
  delete r;
}

std::size_t print(const ddsi_sertype*, const ddsi_serdata* d, char* buf, std::size_t size) {
  const int n = std::snprintf(buf, size, "(%u bytes of CDR)", reinterpret_cast<const RawSerdata*>(d)->size);
  return n < 0 ? 0 : static_cast<std::size_t>(n);
}

void get_keyhash(const ddsi_serdata*, ddsi_keyhash* buf, bool) { std::memset(buf, 0, sizeof *buf); }

const ddsi_serdata_ops kSerdataOps = {
    eqkey,     get_size,     from_ser,   from_ser_iov,      from_keyhash, from_sample, to_ser,      to_ser_ref,
    to_ser_unref, to_sample, to_untyped, untyped_to_sample, free_serdata, print,       get_keyhash,
#ifdef DDS_HAS_SHM
    nullptr,   nullptr,
#endif
};

void free_sertype(ddsi_sertype* t) {
  ddsi_sertype_fini(t);
  delete reinterpret_cast<RawSertype*>(t);
}
void zero_samples(const ddsi_sertype*, void* samples, std::size_t count) {
  auto* s = static_cast<RawCdrSample*>(samples);
  for (std::size_t i = 0; i < count; ++i) s[i] = RawCdrSample{};
}
void realloc_samples(void** ptrs, const ddsi_sertype*, void* old, std::size_t oldcount, std::size_t count) {
  auto* p = static_cast<RawCdrSample*>(std::realloc(old, count * sizeof(RawCdrSample)));
  for (std::size_t i = oldcount; p && i < count; ++i) p[i] = RawCdrSample{};
  for (std::size_t i = 0; i < count; ++i) ptrs[i] = p ? p + i : nullptr;
}
void free_samples(const ddsi_sertype*, void** ptrs, std::size_t, dds_free_op_t op) {
  // The samples own nothing (they point into serdata); only the array itself may be ours to free.
  if ((op & DDS_FREE_ALL_BIT) && ptrs[0]) std::free(ptrs[0]);
}
bool equal(const ddsi_sertype*, const ddsi_sertype*) { return true; }  // same name, same ops: same type
std::uint32_t hash(const ddsi_sertype*) { return 0; }
std::size_t serialized_size(const ddsi_sertype*, const void* sample) { return static_cast<const RawCdrSample*>(sample)->size; }
bool serialize_into(const ddsi_sertype*, const void* sample, void* dst, std::size_t dst_size) {
  const auto* s = static_cast<const RawCdrSample*>(sample);
  if (dst_size < s->size) return false;
  std::memcpy(dst, s->data, s->size);
  return true;
}

const ddsi_sertype_ops kSertypeOps = {
    ddsi_sertype_v0, nullptr, free_sertype, zero_samples, realloc_samples, free_samples, equal, hash,
    nullptr,  // type_id: no XTypes type information (a peer matches on the type name)
    nullptr,  // type_map
    nullptr,  // type_info
    nullptr,  // derive_sertype: XCDR1 only
    serialized_size, serialize_into,
};

}  // namespace

ddsi_sertype* make_raw_cdr_sertype(const std::string& type_name) {
  auto* t = new RawSertype;
  ddsi_sertype_init(&t->c, type_name.c_str(), &kSertypeOps, &kSerdataOps, /*topickind_no_key=*/true);
  return &t->c;
}

ddsi_serdata* make_raw_cdr_serdata(const ddsi_sertype* type, const std::uint8_t* data, std::size_t size) {
  if (size > UINT32_MAX) return nullptr;
  RawSerdata* d = new_serdata(type, SDK_DATA, size);
  if (!d) return nullptr;
  if (size) std::memcpy(d->bytes, data, size);
  return &d->c;
}

const std::uint8_t* raw_cdr_bytes(const ddsi_serdata* d, std::size_t& size) {
  if (!d || d->ops != &kSerdataOps) return nullptr;
  const auto* r = reinterpret_cast<const RawSerdata*>(d);
  size = r->size;
  return r->bytes;
}

}  // namespace robot::bridge::ros2
