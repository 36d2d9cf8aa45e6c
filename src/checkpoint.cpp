#include "checkpoint.h"

#include <fstream>
#include <sstream>

namespace rolldem {

namespace {

constexpr char kMagic[8] = {'R', 'D', 'E', 'M', 'C', 'K', 'P', 'T'};
constexpr std::size_t kHeader = sizeof kMagic + sizeof(std::uint32_t) + sizeof(std::uint64_t);
constexpr std::size_t kChecksum = sizeof(std::uint64_t);

std::uint64_t fnv1a(const char* data, std::size_t size) {
  std::uint64_t hash = 0xcbf29ce484222325ull;
  for (std::size_t i = 0; i < size; ++i)
    hash = (hash ^ static_cast<unsigned char>(data[i])) * 0x100000001b3ull;
  return hash;
}

template <typename T>
void append(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

template <typename T>
T load(const std::string& in, std::size_t at) {
  T value;
  std::memcpy(&value, in.data() + at, sizeof(T));
  return value;
}

}  // namespace

std::string CheckpointWriter::file() const {
  std::string out(kMagic, sizeof kMagic);
  append(out, kCheckpointVersion);
  append(out, static_cast<std::uint64_t>(payload_.size()));
  out += payload_;
  append(out, fnv1a(out.data(), out.size()));
  return out;
}

CheckpointReader::CheckpointReader(std::string file, std::string name)
    : file_(std::move(file)), name_(std::move(name)) {
  if (file_.size() < sizeof kMagic || std::memcmp(file_.data(), kMagic, sizeof kMagic) != 0)
    throw CheckpointError(name_ + ": not a rolldem checkpoint (no RDEMCKPT magic)");
  if (file_.size() < kHeader + kChecksum)
    throw CheckpointError(name_ + ": truncated: " + std::to_string(file_.size()) +
                          " bytes, shorter than a header");
  const auto version = load<std::uint32_t>(file_, sizeof kMagic);
  if (version != kCheckpointVersion)
    throw CheckpointError(name_ + ": checkpoint format version " + std::to_string(version) +
                          ", this rolldem reads version " + std::to_string(kCheckpointVersion));
  const auto payload = load<std::uint64_t>(file_, sizeof kMagic + sizeof(std::uint32_t));
  const std::size_t body = file_.size() - kHeader - kChecksum;
  if (payload != body)
    throw CheckpointError(name_ + ": " + (payload > body ? "truncated" : "corrupted") + ": " +
                          std::to_string(file_.size()) + " bytes, the header announces " +
                          std::to_string(payload + kHeader + kChecksum));
  const std::size_t sum_at = file_.size() - kChecksum;
  if (load<std::uint64_t>(file_, sum_at) != fnv1a(file_.data(), sum_at))
    throw CheckpointError(name_ + ": corrupted: checksum mismatch");
  at_ = kHeader;
  end_ = sum_at;
}

CheckpointReader CheckpointReader::open(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CheckpointError(path.string() + ": cannot be read");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) throw CheckpointError(path.string() + ": read error");
  return CheckpointReader(std::move(bytes).str(), path.string());
}

void CheckpointReader::refuse(const std::string& what) const {
  throw CheckpointError(name_ + ": " + what);
}

void CheckpointReader::corrupted(const std::string& what) const { refuse("corrupted: " + what); }

void CheckpointReader::take(void* out, std::size_t bytes) {
  if (bytes > end_ - at_) corrupted("a field runs past the end of the payload");
  std::memcpy(out, file_.data() + at_, bytes);
  at_ += bytes;
}

std::size_t CheckpointReader::length() {
  std::uint64_t n = 0;
  field(n);
  // Every element takes at least one byte: a longer length cannot be real.
  if (n > end_ - at_) corrupted("a length of " + std::to_string(n) + " exceeds the payload");
  return static_cast<std::size_t>(n);
}

void CheckpointReader::finish() const {
  if (at_ != end_)
    corrupted(std::to_string(end_ - at_) + " bytes left over after the last field");
}

void write_simulation(CheckpointWriter& w, const Simulation& sim) {
  w(sim.broad_phase().skin(), sim.grains, sim.walls, sim.grain_contact, sim.wall_contact,
    sim.body_force, sim.plates, sim.footings, sim.dt, sim.internals());
}

void read_simulation(CheckpointReader& r, Simulation& sim) {
  double skin = 0.0;
  Grains grains;
  Walls walls;
  r(skin, grains, walls);
  if (skin != sim.broad_phase().skin() || grains.size() != sim.grains.size() ||
      walls.size() != sim.walls.size())
    r.refuse(
        "holds " + std::to_string(grains.size()) + " grains and " +
        std::to_string(walls.size()) + " walls, this scene " + std::to_string(sim.grains.size()) +
        " and " + std::to_string(sim.walls.size()) + " (or another broad-phase skin)");
  if (grains.I.size() != grains.size()) r.corrupted("grain arrays of different lengths");
  if (!grains.external_loads_consistent()) r.corrupted("grain arrays of different lengths");
  if (grains.held.size() != grains.size()) r.corrupted("grain arrays of different lengths");
  SimulationInternals internals;
  r(sim.grain_contact, sim.wall_contact, sim.body_force, sim.plates, sim.footings, sim.dt, internals);
  for (const PlateContact& c : sim.plates.contacts)
    if (c.grain >= grains.size()) r.corrupted("a plate contact names a missing grain");
  for (const Footing& f : sim.footings)
    if (f.wall >= walls.size()) r.corrupted("a footing names a missing wall");
  sim.grains = std::move(grains);
  sim.walls = std::move(walls);
  try {
    sim.restore(internals);
  } catch (const std::invalid_argument& e) {
    r.corrupted(e.what());
  }
}

}  // namespace rolldem
