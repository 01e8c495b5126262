#include "accessor_reader.h"

#include <algorithm>
#include <cstring>
#include <limits>

namespace rigcook::gltf {
namespace {

int ComponentBytes(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;
  }
}

bool IsUnsignedType(int component_type) {
  return component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
         component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ||
         component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
}

// One component as double: exact for every glTF component type.
double LoadComponent(const uint8_t* p, int component_type, bool normalized) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const double v = static_cast<int8_t>(p[0]);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
      const double v = p[0];
      return normalized ? v / 255.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t s;
      std::memcpy(&s, p, 2);
      return normalized ? std::max(s / 32767.0, -1.0) : s;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t s;
      std::memcpy(&s, p, 2);
      return normalized ? s / 65535.0 : s;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      uint32_t u;
      std::memcpy(&u, p, 4);
      return normalized ? u / 4294967295.0 : u;
    }
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float f;
      std::memcpy(&f, p, 4);
      return f;
    }
    default: return 0.0;
  }
}

std::string AccessorName(int index, const std::string& purpose) {
  return "accessor " + std::to_string(index) + " (" + purpose + ")";
}

// A checked view of strided element data inside one buffer.
struct ElementSpan {
  const uint8_t* base = nullptr;
  size_t stride = 0;
};

Status ResolveView(const AccessorContext& context, int view_index, size_t byte_offset,
                   size_t count, size_t element_bytes, size_t alignment, bool allow_stride,
                   const std::string& object, ElementSpan* span) {
  const tinygltf::Model& model = *context.model;
  if (view_index < 0 || static_cast<size_t>(view_index) >= model.bufferViews.size()) {
    return InvalidInput(context.file, object,
                        "bufferView " + std::to_string(view_index) + " is out of range");
  }
  const tinygltf::BufferView& view = model.bufferViews[view_index];
  if (view.buffer < 0 || static_cast<size_t>(view.buffer) >= model.buffers.size()) {
    return InvalidInput(context.file, object, "bufferView " + std::to_string(view_index) +
                                                  " names buffer " + std::to_string(view.buffer) +
                                                  ", out of range");
  }
  const std::vector<unsigned char>& data = model.buffers[view.buffer].data;
  if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset) {
    return InvalidInput(context.file, object,
                        "bufferView " + std::to_string(view_index) + " (bytes " +
                            std::to_string(view.byteOffset) + " + " +
                            std::to_string(view.byteLength) + ") exceeds buffer " +
                            std::to_string(view.buffer) + " (" + std::to_string(data.size()) +
                            " bytes)");
  }
  size_t stride = element_bytes;
  if (allow_stride && view.byteStride != 0) {
    if (view.byteStride < element_bytes || view.byteStride % alignment != 0) {
      return InvalidInput(context.file, object,
                          "byteStride " + std::to_string(view.byteStride) +
                              " is smaller than the element or misaligned");
    }
    stride = view.byteStride;
  }
  if (byte_offset > view.byteLength) {
    return InvalidInput(context.file, object, "byteOffset is past the end of its bufferView");
  }
  const size_t available = view.byteLength - byte_offset;
  // Needed bytes: stride * (count - 1) + element_bytes, computed without overflow.
  if (count > 0) {
    const size_t limit = std::numeric_limits<size_t>::max() / 2;
    if (count - 1 > (limit - element_bytes) / stride ||
        stride * (count - 1) + element_bytes > available) {
      return InvalidInput(context.file, object,
                          std::to_string(count) + " elements of " + std::to_string(element_bytes) +
                              " bytes (stride " + std::to_string(stride) + ") exceed bufferView " +
                              std::to_string(view_index) + " (" + std::to_string(available) +
                              " bytes available)");
    }
  }
  span->base = data.data() + view.byteOffset + byte_offset;
  span->stride = stride;
  return Status::Ok();
}

// Reads the accessor as doubles into `out` (count * components).
template <typename T>
Status ReadAccessor(const AccessorContext& context, int index, int components_expected,
                    const std::string& purpose, bool require_integer, std::vector<T>* out) {
  const tinygltf::Model& model = *context.model;
  const std::string object = AccessorName(index, purpose);
  if (index < 0 || static_cast<size_t>(index) >= model.accessors.size()) {
    return InvalidInput(context.file, "accessor " + std::to_string(index),
                        "out of range (" + purpose + ", " + std::to_string(model.accessors.size()) +
                            " accessors)");
  }
  const tinygltf::Accessor& accessor = model.accessors[index];
  const int components = ComponentsOf(accessor.type);
  const int component_bytes = ComponentBytes(accessor.componentType);
  if (components == 0 || component_bytes == 0) {
    return InvalidInput(context.file, object, "unknown type or componentType");
  }
  if (components != components_expected) {
    return InvalidInput(context.file, object,
                        "has " + std::to_string(components) + " components, expected " +
                            std::to_string(components_expected));
  }
  if (require_integer && (!IsUnsignedType(accessor.componentType) || accessor.normalized)) {
    return InvalidInput(context.file, object, "must be an unnormalized unsigned integer type");
  }
  const size_t count = accessor.count;
  const size_t element_bytes = static_cast<size_t>(components) * component_bytes;
  ElementSpan span;
  if (accessor.bufferView >= 0) {
    // Vertex attributes may be strided; matrices have column padding rules we
    // do not need for the float MAT4 we read, so plain stride rules apply.
    RIGCOOK_RETURN_IF_ERROR(ResolveView(context, accessor.bufferView, accessor.byteOffset, count,
                                        element_bytes, component_bytes, true, object, &span));
  } else if (count > context.max_virtual_elements) {
    return InvalidInput(context.file, object,
                        "declares " + std::to_string(count) +
                            " elements with no bufferView, more than the input size allows");
  }
  out->assign(count * components, T{});
  if (span.base != nullptr) {
    for (size_t e = 0; e < count; ++e) {
      const uint8_t* element = span.base + e * span.stride;
      for (int c = 0; c < components; ++c) {
        (*out)[e * components + c] = static_cast<T>(
            LoadComponent(element + c * component_bytes, accessor.componentType, accessor.normalized));
      }
    }
  }
  if (accessor.sparse.isSparse) {
    const auto& sparse = accessor.sparse;
    const size_t sparse_count = static_cast<size_t>(sparse.count);
    if (sparse.count < 0 || sparse_count > count) {
      return InvalidInput(context.file, object, "sparse count exceeds the accessor count");
    }
    const int index_bytes = ComponentBytes(sparse.indices.componentType);
    if (!IsUnsignedType(sparse.indices.componentType)) {
      return InvalidInput(context.file, object, "sparse indices have a bad componentType");
    }
    ElementSpan index_span, value_span;
    RIGCOOK_RETURN_IF_ERROR(ResolveView(context, sparse.indices.bufferView,
                                        sparse.indices.byteOffset, sparse_count, index_bytes,
                                        index_bytes, false, object + " sparse indices", &index_span));
    RIGCOOK_RETURN_IF_ERROR(ResolveView(context, sparse.values.bufferView, sparse.values.byteOffset,
                                        sparse_count, element_bytes, component_bytes, false,
                                        object + " sparse values", &value_span));
    for (size_t s = 0; s < sparse_count; ++s) {
      const double target =
          LoadComponent(index_span.base + s * index_bytes, sparse.indices.componentType, false);
      if (target >= static_cast<double>(count)) {
        return InvalidInput(context.file, object,
                            "sparse index " + std::to_string(s) + " is out of range");
      }
      const size_t e = static_cast<size_t>(target);
      for (int c = 0; c < components; ++c) {
        (*out)[e * components + c] = static_cast<T>(LoadComponent(
            value_span.base + s * element_bytes + c * component_bytes, accessor.componentType,
            accessor.normalized));
      }
    }
  }
  return Status::Ok();
}

}  // namespace

int ComponentsOf(int accessor_type) {
  switch (accessor_type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    case TINYGLTF_TYPE_MAT2: return 4;
    case TINYGLTF_TYPE_MAT3: return 9;
    case TINYGLTF_TYPE_MAT4: return 16;
    default: return 0;
  }
}

Status ReadFloats(const AccessorContext& context, int index, int components_expected,
                  const std::string& purpose, std::vector<float>* out) {
  return ReadAccessor(context, index, components_expected, purpose, false, out);
}

Status ReadUnsigned(const AccessorContext& context, int index, int components_expected,
                    const std::string& purpose, std::vector<uint32_t>* out) {
  return ReadAccessor(context, index, components_expected, purpose, true, out);
}

StatusOr<size_t> AccessorCount(const AccessorContext& context, int index,
                               const std::string& purpose) {
  if (index < 0 || static_cast<size_t>(index) >= context.model->accessors.size()) {
    return InvalidInput(context.file, "accessor " + std::to_string(index),
                        "out of range (" + purpose + ")");
  }
  return static_cast<size_t>(context.model->accessors[index].count);
}

}  // namespace rigcook::gltf
