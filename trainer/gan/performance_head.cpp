#include "gan/performance_head.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <unordered_map>

#include "nn/adam.hpp"
#include "nn/serialize.hpp"
#include "nn/state_io.hpp"
#include "robogan/atomic_file.hpp"
#include "sim/j_identity.hpp"
#include "sim/rank_correlation.hpp"

namespace robogan::gan {

namespace fs = std::filesystem;

namespace {

constexpr const char* kHeadMagic = "RGH1";
constexpr std::uint32_t kHeadVersion = 1;
constexpr std::uint64_t kSplitStream = 11;
constexpr std::uint64_t kInitStream = 12;
constexpr std::uint64_t kBatchStream = 13;

// Held-out terrains: a fixed draw from the seed, so that training and evaluate_head agree.
std::vector<bool> validation_split(std::size_t terrains, const HeadConfig& c) {
  Rng rng(mix_seed(c.seed, kSplitStream));
  std::vector<bool> held(terrains, false);
  for (std::size_t i = 0; i < terrains; ++i) held[i] = rng.uniform() < c.validation_fraction;
  return held;
}

struct Batch {
  Mat maps, designs, target;
  std::vector<int> terrain_of;
};

// mirrored[k]: terrain k enters as its mirror image with every design mirrored too, the same J
// (J averages the mirror pair, so it is exactly mirror-symmetric): twice the terrains for free.
Batch make_batch(const HeadData& data, const std::vector<std::size_t>& terrains, const std::vector<nn::Vec>& maps,
                 const std::vector<nn::Vec>& mirrored_maps, const std::vector<bool>& mirrored, double j_scale_m) {
  Batch b;
  std::size_t n = 0;
  for (std::size_t t : terrains) n += data.designs[t].size();
  b.maps.resize(kMapCells, static_cast<Eigen::Index>(terrains.size()));
  std::vector<Design> ds;
  ds.reserve(n);
  b.target.resize(1, static_cast<Eigen::Index>(n));
  for (std::size_t k = 0; k < terrains.size(); ++k) {
    const std::size_t t = terrains[k];
    const bool m = !mirrored.empty() && mirrored[k];
    b.maps.col(static_cast<Eigen::Index>(k)) = m ? mirrored_maps[t] : maps[t];
    for (std::size_t i = 0; i < data.designs[t].size(); ++i) {
      b.target(0, static_cast<Eigen::Index>(ds.size())) = data.j_m[t][i] / j_scale_m;
      ds.push_back(m ? mirror(data.designs[t][i]) : data.designs[t][i]);
      b.terrain_of.push_back(static_cast<int>(k));
    }
  }
  b.designs = one_hot_batch(ds);
  return b;
}

std::vector<nn::Vec> terrain_maps(const HeadData& data, const NetConfig& net, bool mirrored = false) {
  std::vector<nn::Vec> maps;
  maps.reserve(data.terrain_seeds.size());
  for (std::uint64_t s : data.terrain_seeds) {
    const Terrain t = terrain_from_seed(s);
    maps.push_back(encoder_input(mirrored ? mirror(t) : t, net));
  }
  return maps;
}

}  // namespace

std::size_t HeadData::samples() const {
  std::size_t n = 0;
  for (const auto& d : designs) n += d.size();
  return n;
}

HeadData load_head_data(const std::string& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("head-samples-", 0) == 0 && e.path().extension() == ".csv") files.push_back(e.path());
  }
  if (ec) throw std::runtime_error(dir + ": " + ec.message());
  if (files.empty()) throw std::runtime_error(dir + ": no head-samples-*.csv files (make them with head-data)");
  std::sort(files.begin(), files.end());
  std::vector<HeadSample> samples;
  std::string j_identity;
  HeadChunkSpec spec;
  for (const fs::path& p : files) {
    std::string err;
    const auto text = read_file(p.string(), &err);
    if (!text) throw std::runtime_error(err);
    const HeadChunk c = parse_chunk_csv(*text, p.string());
    if (p.filename() != chunk_file_name(c.spec.chunk))  // a copied chunk would count its samples twice
      throw std::runtime_error(p.string() + " holds chunk " + std::to_string(c.spec.chunk) + ", which is " + chunk_file_name(c.spec.chunk));
    if (p == files.front()) {
      j_identity = c.j_identity;
      spec = c.spec;
    }
    if (c.j_identity != j_identity) {
      throw std::runtime_error(p.string() + " holds J of \"" + c.j_identity + "\", the others \"" + j_identity + "\"");
    }
    // Chunks of another seed or size are another sample of terrains and designs (two head-data
    // runs into one directory), not more of this one.
    if (!same_data_set(c.spec, spec)) {
      throw std::runtime_error(p.string() + " was made with " + spec_text(c.spec) + ", " + files.front().string() + " with " +
                               spec_text(spec) + ": one head-data run's chunks only");
    }
    samples.insert(samples.end(), c.rows.begin(), c.rows.end());
  }
  return head_data_from(samples, j_identity);
}

HeadData head_data_from(const std::vector<HeadSample>& samples, std::string j_identity) {
  HeadData data;
  data.j_identity = std::move(j_identity);
  std::unordered_map<std::uint64_t, std::size_t> group;
  for (const HeadSample& s : samples) {
    const auto [at, is_new] = group.emplace(s.terrain_seed, data.terrain_seeds.size());
    if (is_new) {
      data.terrain_seeds.push_back(s.terrain_seed);
      data.designs.emplace_back();
      data.j_m.emplace_back();
    }
    data.designs[at->second].push_back(s.design);
    data.j_m[at->second].push_back(s.j_m);
  }
  return data;
}

PerformanceHead::PerformanceHead(const HeadConfig& c) : config(c) {
  Rng rng(mix_seed(c.seed, kInitStream));
  net = Discriminator(c.net, rng);
}

Mat PerformanceHead::predict_m(const Mat& maps, TerrainOf terrain_of, const Mat& designs) {
  return net.forward(maps, terrain_of, designs) * config.j_scale_m;
}

HeadFit evaluate_head(PerformanceHead& head, const HeadData& data) {
  const std::vector<bool> held = validation_split(data.terrain_seeds.size(), head.config);
  const std::vector<nn::Vec> maps = terrain_maps(data, head.config.net);
  HeadFit fit;
  double se_train = 0, se_val = 0, rho = 0;
  std::size_t n_train = 0, n_val = 0;
  for (std::size_t t = 0; t < data.terrain_seeds.size(); ++t) {
    const Batch b = make_batch(data, {t}, maps, {}, {}, head.config.j_scale_m);
    const Mat pred = head.predict_m(b.maps, b.terrain_of, b.designs);
    const Eigen::Index n = pred.cols();
    const double se = ((pred.row(0) - b.target.row(0) * head.config.j_scale_m).array().square()).sum();
    if (held[t]) {
      se_val += se;
      n_val += static_cast<std::size_t>(n);
      std::vector<double> p(pred.data(), pred.data() + n);
      rho += sim::spearman(p, data.j_m[t]);
      ++fit.validation_terrains;
    } else {
      se_train += se;
      n_train += static_cast<std::size_t>(n);
      ++fit.train_terrains;
    }
  }
  fit.train_rmse_m = n_train ? std::sqrt(se_train / static_cast<double>(n_train)) : 0.0;
  fit.validation_rmse_m = n_val ? std::sqrt(se_val / static_cast<double>(n_val)) : 0.0;
  fit.validation_spearman = fit.validation_terrains ? rho / fit.validation_terrains : 0.0;
  return fit;
}

HeadFit train_head(PerformanceHead& head, const HeadData& data, const std::function<void(int, int)>& progress) {
  const HeadConfig& c = head.config;
  const std::vector<bool> held = validation_split(data.terrain_seeds.size(), c);
  std::vector<std::size_t> train;
  for (std::size_t t = 0; t < held.size(); ++t)
    if (!held[t]) train.push_back(t);
  if (train.empty()) throw std::runtime_error("head-train: no training terrains left after the validation split");
  const std::vector<nn::Vec> maps = terrain_maps(data, c.net), mirrored_maps = terrain_maps(data, c.net, true);
  nn::Adam adam(head.net.params(), nn::AdamConfig{c.lr, 0.9, 0.999, 1e-8});
  Rng rng(mix_seed(c.seed, kBatchStream));
  // A mirrored terrain is a free sample only of a J that averages the mirror pair.
  const bool symmetric = sim::mirror_symmetric(data.j_identity);
  const std::size_t per = std::min<std::size_t>(static_cast<std::size_t>(c.terrains_per_batch), train.size());
  for (int step = 0; step < c.steps; ++step) {
    // A batch of distinct terrains: a partial Fisher-Yates shuffle.
    for (std::size_t i = 0; i < per; ++i) std::swap(train[i], train[i + rng.below(static_cast<std::uint32_t>(train.size() - i))]);
    std::vector<bool> mirrored(per);
    for (std::size_t i = 0; i < per; ++i) mirrored[i] = rng.bernoulli(0.5) && symmetric;  // drawn either way
    const Batch b = make_batch(data, std::vector<std::size_t>(train.begin(), train.begin() + static_cast<std::ptrdiff_t>(per)),
                               maps, mirrored_maps, mirrored, c.j_scale_m);
    const Mat pred = head.net.forward(b.maps, b.terrain_of, b.designs);
    const Mat grad = 2.0 * (pred - b.target) / static_cast<double>(pred.cols());
    head.net.backward(grad);
    adam.step();
    if (progress) progress(step + 1, c.steps);
  }
  return evaluate_head(head, data);
}

std::string head_file_bytes(PerformanceHead& head, const std::string& j_identity) {
  nn::ByteWriter w;
  const HeadConfig& c = head.config;
  w.str(j_identity);
  for (int v : {c.net.feature_dim, c.net.conv_channels, c.net.conv_layers, c.net.conv_stride, c.net.hidden, c.net.hidden_layers})
    w.u32(static_cast<std::uint32_t>(v));
  w.f64(c.net.input_scale_per_m);
  w.f64(c.j_scale_m);
  w.u64(c.seed);
  nn::write_params(w, head.net.params());
  return nn::wrap_container(kHeadMagic, kHeadVersion, w.bytes());
}

PerformanceHead parse_head_file(const std::string& bytes, const std::string& source, std::string* j_identity) {
  try {
    std::uint32_t version = 0;
    nn::ByteReader r(nn::unwrap_container(bytes, kHeadMagic, kHeadVersion, &version));
    const std::string identity = r.str();
    HeadConfig c;
    int* fields[] = {&c.net.feature_dim, &c.net.conv_channels, &c.net.conv_layers, &c.net.conv_stride, &c.net.hidden,
                     &c.net.hidden_layers};
    for (int* f : fields) {
      const std::uint32_t v = r.u32();
      if (v < 1 || v > 4096) throw nn::SerializeError("network size " + std::to_string(v) + " out of range");
      *f = static_cast<int>(v);
    }
    c.net.input_scale_per_m = r.f64();
    c.j_scale_m = r.f64();
    c.seed = r.u64();
    PerformanceHead head(c);
    nn::read_params(r, head.net.params());
    if (!r.at_end()) throw nn::SerializeError("trailing bytes");
    if (j_identity) *j_identity = identity;
    return head;
  } catch (const nn::SerializeError& e) {
    throw std::runtime_error(source + ": not a performance head file (" + e.what() + ")");
  }
}

}  // namespace robogan::gan
