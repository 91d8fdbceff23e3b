#include "modular_policy.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "robogan/atomic_file.hpp"
#include "robogan/model_format.hpp"
#include "robogan/random.hpp"

namespace robogan::sim {
namespace {

using S = PolicyShape;
constexpr int kH = S::kState, kM = S::kMessage;

// Where each layer's weights (column-major, rows x cols) and bias sit in the parameter vector.
struct Layer {
  int offset = 0, rows = 0, cols = 0;
  int size() const { return rows * (cols + 1); }
};
struct LimbLayers {
  Layer in, up, update, out;
};
struct Layout {
  std::array<LimbLayers, 3> limb;
  Layer chassis_in, chassis_update;
  std::array<Layer, kPortCount> down;
  int total = 0;
  explicit Layout(bool knees) {
    auto add = [&](Layer& l, int rows, int cols) {
      l = {total, rows, cols};
      total += l.size();
    };
    for (std::size_t t = 0; t < 3; ++t) {
      add(limb[t].in, kH, S::inputs(kLimbTypes[t], knees));
      add(limb[t].up, kM, kH);
      add(limb[t].update, kH, kH + kM);
      add(limb[t].out, S::outputs(kLimbTypes[t], knees), kH);
    }
    add(chassis_in, kH, S::kChassisInputs);
    add(chassis_update, kH, kH + kPortCount * kM);
    for (Layer& l : down) add(l, kM, kH);
  }
};
const Layout& layout(bool knees) {
  static const Layout rigid(false), with_knees(true);
  return knees ? with_knees : rigid;
}

// y = W x + b, with x given as a pointer to cols values.
template <typename Out>
void affine(const std::vector<double>& theta, const Layer& l, const double* x, Out& y) {
  const Eigen::Map<const Eigen::MatrixXd> w(theta.data() + l.offset, l.rows, l.cols);
  const Eigen::Map<const Eigen::VectorXd> b(theta.data() + l.offset + l.rows * l.cols, l.rows);
  const Eigen::Map<const Eigen::VectorXd> xv(x, l.cols);
  y.noalias() = w * xv;
  y += b;
}

using StateVec = Eigen::Matrix<double, kH, 1>;
using MsgVec = Eigen::Matrix<double, kM, 1>;

}  // namespace

int PolicyShape::inputs(Module m, bool knees) {
  const int knee = knees ? kKneeInputs : 0;
  switch (m) {
    case Module::kLeg: return kLegInputs + knee;
    case Module::kWheel: return kWheelInputs;
    case Module::kLegWheel: return kLegWheelInputs + knee;
    case Module::kNone: break;
  }
  return 0;
}

int PolicyShape::outputs(Module m, bool knees) {
  const int knee = knees ? kKneeOutputs : 0;
  switch (m) {
    case Module::kLeg: return kLegOutputs + knee;
    case Module::kWheel: return kWheelOutputs;
    case Module::kLegWheel: return kLegWheelOutputs + knee;
    case Module::kNone: break;
  }
  return 0;
}

int limb_type_index(Module m) {
  for (std::size_t t = 0; t < kLimbTypes.size(); ++t)
    if (kLimbTypes[t] == m) return static_cast<int>(t);
  return -1;
}

ModularPolicy::ModularPolicy(bool knees) : theta_(static_cast<std::size_t>(layout(knees).total), 0.0) {}

int ModularPolicy::parameter_count(bool knees) { return layout(knees).total; }

std::optional<ModularPolicy> ModularPolicy::from_parameters(std::vector<double> theta) {
  for (bool knees : {false, true}) {
    if (theta.size() != static_cast<std::size_t>(parameter_count(knees))) continue;
    ModularPolicy p(knees);
    p.theta_ = std::move(theta);
    return p;
  }
  return std::nullopt;
}

ModularPolicy ModularPolicy::with_knees() const {
  if (drives_knees()) return *this;
  ModularPolicy p(true);
  const Layout &from = layout(false), &to = layout(true);
  // Each layer's weights into the top-left of its wider one (column-major), its bias on top.
  auto copy = [&](const Layer& a, const Layer& b) {
    for (int j = 0; j < a.cols; ++j)
      for (int i = 0; i < a.rows; ++i)
        p.theta_[static_cast<std::size_t>(b.offset + i + j * b.rows)] = theta_[static_cast<std::size_t>(a.offset + i + j * a.rows)];
    for (int i = 0; i < a.rows; ++i)
      p.theta_[static_cast<std::size_t>(b.offset + b.rows * b.cols + i)] = theta_[static_cast<std::size_t>(a.offset + a.rows * a.cols + i)];
  };
  for (std::size_t t = 0; t < 3; ++t) {
    copy(from.limb[t].in, to.limb[t].in);
    copy(from.limb[t].up, to.limb[t].up);
    copy(from.limb[t].update, to.limb[t].update);
    copy(from.limb[t].out, to.limb[t].out);
  }
  copy(from.chassis_in, to.chassis_in);
  copy(from.chassis_update, to.chassis_update);
  for (std::size_t k = 0; k < kPortCount; ++k) copy(from.down[k], to.down[k]);
  return p;
}

ModularPolicy ModularPolicy::initial(std::uint64_t seed, bool knees) {
  ModularPolicy p(knees);
  Rng rng(mix_seed(seed, 0x90c1));
  auto fill = [&](const Layer& l) {
    const double scale = 1.0 / std::sqrt(static_cast<double>(l.cols));
    for (int i = 0; i < l.rows * l.cols; ++i) p.theta_[static_cast<std::size_t>(l.offset + i)] = scale * rng.normal();
  };
  const Layout& L = layout(knees);
  for (const LimbLayers& t : L.limb) {
    fill(t.in);
    fill(t.up);
    fill(t.update);  // t.out stays 0
  }
  fill(L.chassis_in);
  fill(L.chassis_update);
  for (const Layer& l : L.down) fill(l);
  return p;
}

void ModularPolicy::forward(const Design& design, const std::array<double, PolicyShape::kChassisInputs>& chassis_inputs,
                            const std::array<NodeVector, kPortCount>& inputs,
                            std::array<NodeVector, kPortCount>& outputs) const {
  const Layout& L = layout(drives_knees());
  std::array<StateVec, kPortCount> h;
  StateVec hc;
  affine(theta_, L.chassis_in, chassis_inputs.data(), hc);
  hc = hc.array().tanh();
  for (std::size_t p = 0; p < kPortCount; ++p) {
    const int t = limb_type_index(design.ports[p]);
    if (t < 0) continue;
    affine(theta_, L.limb[static_cast<std::size_t>(t)].in, inputs[p].data(), h[p]);
    h[p] = h[p].array().tanh();
  }
  Eigen::Matrix<double, kH + kPortCount * kM, 1> chassis_in;
  Eigen::Matrix<double, kH + kM, 1> limb_in;
  for (int round = 0; round < PolicyShape::kRounds; ++round) {
    // Limbs to chassis: messages concatenated in port order, zero from an empty port.
    chassis_in.head<kH>() = hc;
    for (std::size_t p = 0; p < kPortCount; ++p) {
      MsgVec m = MsgVec::Zero();
      const int t = limb_type_index(design.ports[p]);
      if (t >= 0) {
        affine(theta_, L.limb[static_cast<std::size_t>(t)].up, h[p].data(), m);
        m = m.array().tanh();
      }
      chassis_in.segment<kM>(kH + static_cast<int>(p) * kM) = m;
    }
    affine(theta_, L.chassis_update, chassis_in.data(), hc);
    hc = hc.array().tanh();
    // Chassis to limbs, one head per port: where a limb sits is what its head tells it.
    for (std::size_t p = 0; p < kPortCount; ++p) {
      const int t = limb_type_index(design.ports[p]);
      if (t < 0) continue;
      MsgVec d;
      affine(theta_, L.down[p], hc.data(), d);
      limb_in.head<kH>() = h[p];
      limb_in.tail<kM>() = d.array().tanh();
      affine(theta_, L.limb[static_cast<std::size_t>(t)].update, limb_in.data(), h[p]);
      h[p] = h[p].array().tanh();
    }
  }
  for (std::size_t p = 0; p < kPortCount; ++p) {
    const int t = limb_type_index(design.ports[p]);
    if (t < 0) {
      outputs[p].resize(0);
      continue;
    }
    outputs[p].resize(PolicyShape::outputs(design.ports[p], drives_knees()));
    affine(theta_, L.limb[static_cast<std::size_t>(t)].out, h[p].data(), outputs[p]);
  }
}

namespace {

constexpr char kMagic[4] = {'R', 'G', 'C', '1'};
// The shape numbers a file records, so that a file of another shape is refused by name.
std::array<std::uint32_t, 10> shape_numbers(bool knees) {
  auto u = [](int v) { return static_cast<std::uint32_t>(v); };
  return {u(S::kState),
          u(S::kMessage),
          u(S::kRounds),
          u(S::kChassisInputs),
          u(S::inputs(Module::kLeg, knees)),
          u(S::inputs(Module::kWheel, knees)),
          u(S::inputs(Module::kLegWheel, knees)),
          u(S::outputs(Module::kLeg, knees)),
          u(S::outputs(Module::kWheel, knees)),
          u(S::outputs(Module::kLegWheel, knees))};
}

std::string payload_of(const ModularPolicy& policy) {
  std::string out;
  auto put32 = [&](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>(v >> (8 * i)));
  };
  for (std::uint32_t v : shape_numbers(policy.drives_knees())) put32(v);
  put32(static_cast<std::uint32_t>(policy.parameters().size()));
  for (double d : policy.parameters()) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &d, sizeof bits);
    for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>(bits >> (8 * i)));
  }
  return out;
}

std::uint32_t crc_of(std::string_view bytes) {
  return crc32(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
}

}  // namespace

std::string serialize_policy(const ModularPolicy& policy) {
  const std::string payload = payload_of(policy);
  std::string out(kFileHeaderBytes, '\0');
  write_file_header(reinterpret_cast<std::uint8_t*>(out.data()), kMagic, kPolicyFormatVersion,
                    reinterpret_cast<const std::uint8_t*>(payload.data()), static_cast<std::uint32_t>(payload.size()));
  return out + payload;
}

std::optional<ModularPolicy> parse_policy(std::string_view bytes, std::string* error) {
  auto fail = [&](const std::string& why) -> std::optional<ModularPolicy> {
    if (error) *error = why;
    return std::nullopt;
  };
  if (bytes.size() < 16 || std::memcmp(bytes.data(), kMagic, 4) != 0) return fail("not a robogan policy file (no RGC1 header)");
  const auto* h = reinterpret_cast<const std::uint8_t*>(bytes.data());
  const std::uint32_t version = read_le32(h + 4), size = read_le32(h + 8), crc = read_le32(h + 12);
  if (version != kPolicyFormatVersion)
    return fail("policy format version " + std::to_string(version) + ", this build reads " +
                std::to_string(kPolicyFormatVersion));
  if (size != bytes.size() - 16) return fail("truncated or padded: the header says " + std::to_string(size) +
                                             " payload bytes, the file has " + std::to_string(bytes.size() - 16));
  const std::string_view payload = bytes.substr(16);
  if (crc_of(payload) != crc) return fail("CRC mismatch: the file is damaged");
  const auto* p = reinterpret_cast<const std::uint8_t*>(payload.data());
  const auto rigid = shape_numbers(false), with_knees = shape_numbers(true);
  if (payload.size() < 4 * (rigid.size() + 1)) return fail("payload too short for the shape");
  auto differs = [&](const std::array<std::uint32_t, 10>& shape) {
    for (std::size_t i = 0; i < shape.size(); ++i)
      if (read_le32(p + 4 * i) != shape[i]) return static_cast<int>(i);
    return -1;
  };
  const int off_rigid = differs(rigid), off_knees = differs(with_knees);
  const bool knees = off_knees < 0;
  // Of neither shape: the first field that differs from the shape it agrees with longer.
  if (!knees && off_rigid >= 0)
    return fail("network shape differs from this build's (field " + std::to_string(std::max(off_rigid, off_knees)) + " of the " +
                (off_knees > off_rigid ? "knee" : "rigid") + " shape)");
  const auto& shape = knees ? with_knees : rigid;
  const std::uint32_t n = read_le32(p + 4 * shape.size());
  ModularPolicy policy(knees);
  if (n != policy.parameters().size())
    return fail("parameter count " + std::to_string(n) + ", this build's network has " + std::to_string(policy.parameters().size()));
  if (payload.size() != 4 * (shape.size() + 1) + 8ull * n)
    return fail("payload of " + std::to_string(payload.size()) + " bytes, " + std::to_string(n) + " parameters need " +
                std::to_string(4 * (shape.size() + 1) + 8ull * n));
  const std::uint8_t* q = p + 4 * (shape.size() + 1);
  for (std::uint32_t i = 0; i < n; ++i) {
    std::uint64_t bits = 0;
    for (int k = 0; k < 8; ++k) bits |= static_cast<std::uint64_t>(q[8 * i + static_cast<std::uint32_t>(k)]) << (8 * k);
    double d = 0;
    std::memcpy(&d, &bits, sizeof d);
    if (!std::isfinite(d)) return fail("parameter " + std::to_string(i) + " is not finite");
    policy.parameters()[i] = d;
  }
  return policy;
}

std::optional<ModularPolicy> load_policy_file(const std::string& path, std::string* error) {
  std::string err;
  const auto bytes = read_file(path, &err, 16u << 20);
  if (!bytes) {
    if (error) *error = err;
    return std::nullopt;
  }
  auto policy = parse_policy(*bytes, &err);
  if (!policy && error) *error = path + ": " + err;
  return policy;
}

bool save_policy_file(const std::string& path, const ModularPolicy& policy, std::string* error) {
  return write_file_atomic(path, serialize_policy(policy), error);
}

std::uint32_t policy_crc(const ModularPolicy& policy) { return crc_of(payload_of(policy)); }

std::string policy_hash(const ModularPolicy& policy) {
  char hex[9];
  std::snprintf(hex, sizeof hex, "%08x", policy_crc(policy));
  return hex;
}

}  // namespace robogan::sim
