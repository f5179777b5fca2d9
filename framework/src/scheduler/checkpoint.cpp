#include "checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <set>

#include "grainlab/errors.hpp"
#include "grainlab/number_text.hpp"

namespace grainlab::detail {

void restore_state_checked(const json& j, SimState& s);

// Particle fields as binary (the doubles' bytes, columns one after another): exact, and
// a field of a million grains does not go through a million JSON numbers.
static json fields_json(const Particles& P) {
  json out = json::array();
  for (const auto& f : P.fields) {
    std::vector<std::uint8_t> bytes(f.columns.size() * P.size() * sizeof(double));
    std::size_t at = 0;
    for (const auto& c : f.columns) {
      if (c.size() != P.size())
        throw RunError("particle field '" + f.name + "' has " + std::to_string(c.size()) +
                       " values for " + std::to_string(P.size()) + " particles");
      std::memcpy(bytes.data() + at, c.data(), c.size() * sizeof(double));
      at += c.size() * sizeof(double);
    }
    out.push_back({{"name", f.name}, {"components", f.columns.size()},
                   {"data", json::binary(std::move(bytes))}});
  }
  return out;
}

// A whole number in [lo, hi] at j[key] (or each element of that array), checked before any
// get<integer>(): nlohmann casts a float to the integer type, which is undefined behaviour
// for 1e30 (UBSan, on inputs made for fuzz_checkpoint), and a huge count was allocated.
static void check_whole(const json& v, const std::string& key, double lo, double hi) {
  const auto ok = [&](const json& x) {
    return x.is_number_integer() && double(x.get<json::number_float_t>()) >= lo &&
           double(x.get<json::number_float_t>()) <= hi;
  };
  if (v.is_array()) {
    for (std::size_t a = 0; a < v.size(); ++a)
      if (!ok(v[a]))
        throw InputError("checkpoint: " + key + "[" + std::to_string(a) + "] = " + v[a].dump() +
                         " is not a whole number in [" + number_text(lo) + ", " + number_text(hi) +
                         "]; the file is damaged");
  } else if (!ok(v)) {
    throw InputError("checkpoint: " + key + " = " + v.dump() + " is not a whole number in [" + number_text(lo) +
                     ", " + number_text(hi) + "]; the file is damaged");
  }
}

// Fields a component created before the resume and the checkpoint lacks start at zero.
static void fields_from(const json& j, Particles& P) {
  for (auto& f : P.fields)
    for (auto& c : f.columns) c.assign(P.size(), 0.0);
  for (const auto& f : j) {
    const std::string name = f.at("name").get<std::string>();
    check_whole(f.at("components"), "particles/fields/" + name + "/components", 1, 64);  // a vector, a tensor
    const std::size_t nc = f.at("components").get<std::size_t>();
    const auto& bytes = f.at("data").get_binary();
    if (bytes.size() != nc * P.size() * sizeof(double))
      throw InputError("checkpoint: particle field '" + name + "' holds " +
                       std::to_string(bytes.size()) + " bytes, expected " +
                       std::to_string(nc * P.size() * sizeof(double)));
    ParticleField& pf = P.field(name, nc);
    for (std::size_t c = 0; c < nc; ++c)
      std::memcpy(pf.columns[c].data(), bytes.data() + c * P.size() * sizeof(double),
                  P.size() * sizeof(double));
  }
}

static json particles_json(const Particles& P) {
  return json{{"fields", fields_json(P)},{"id", P.id},       {"x", P.x},   {"y", P.y},   {"z", P.z},   {"vx", P.vx},
              {"vy", P.vy},       {"vz", P.vz}, {"wx", P.wx}, {"wy", P.wy}, {"wz", P.wz},
              {"fx", P.fx},       {"fy", P.fy}, {"fz", P.fz}, {"tx", P.tx}, {"ty", P.ty},
              {"tz", P.tz},       {"radius", P.radius},       {"mass", P.mass},
              {"inertia", P.inertia}, {"material", P.material}};
}

static void particles_from(const json& j, Particles& P) {
  check_whole(j.at("id"), "particles/id", -9.2e18, 9.2e18);
  check_whole(j.at("material"), "particles/material", 0, 65535);
  P.id = j.at("id").get<std::vector<std::int64_t>>();
  auto get = [&](const char* k, std::vector<double>& v) { v = j.at(k).get<std::vector<double>>(); };
  get("x", P.x); get("y", P.y); get("z", P.z);
  get("vx", P.vx); get("vy", P.vy); get("vz", P.vz);
  get("wx", P.wx); get("wy", P.wy); get("wz", P.wz);
  get("fx", P.fx); get("fy", P.fy); get("fz", P.fz);
  get("tx", P.tx); get("ty", P.ty); get("tz", P.tz);
  get("radius", P.radius); get("mass", P.mass); get("inertia", P.inertia);
  P.material = j.at("material").get<std::vector<std::uint16_t>>();
  // A checkpoint is input: every array one value per particle, finite, masses and radii
  // positive, ids unique, before any loop indexes them (a short array was written past).
  const std::size_t n = P.id.size();
  const std::pair<const char*, const std::vector<double>*> arrays[] = {
      {"x", &P.x},   {"y", &P.y},   {"z", &P.z},   {"vx", &P.vx}, {"vy", &P.vy}, {"vz", &P.vz},
      {"wx", &P.wx}, {"wy", &P.wy}, {"wz", &P.wz}, {"fx", &P.fx}, {"fy", &P.fy}, {"fz", &P.fz},
      {"tx", &P.tx}, {"ty", &P.ty}, {"tz", &P.tz}, {"radius", &P.radius}, {"mass", &P.mass},
      {"inertia", &P.inertia}};
  for (const auto& [name, v] : arrays) {
    if (v->size() != n)
      throw InputError("checkpoint: particles/" + std::string(name) + " has " + std::to_string(v->size()) +
                       " values for " + std::to_string(n) + " particle ids; the file is damaged");
    for (std::size_t a = 0; a < n; ++a)
      if (!std::isfinite((*v)[a]) || ((name == std::string("radius") || name == std::string("mass") ||
                                       name == std::string("inertia")) && !((*v)[a] > 0)))
        throw InputError("checkpoint: particles/" + std::string(name) + "[" + std::to_string(a) + "] = " +
                         number_text((*v)[a]) + " is not a valid value; the file is damaged");
  }
  if (P.material.size() != n)
    throw InputError("checkpoint: particles/material has " + std::to_string(P.material.size()) + " values for " +
                     std::to_string(n) + " particle ids; the file is damaged");
  std::set<std::int64_t> ids(P.id.begin(), P.id.end());
  if (ids.size() != n) throw InputError("checkpoint: particles/id holds a duplicate id; the file is damaged");
  P.inv_mass.resize(P.size());
  P.inv_inertia.resize(P.size());
  for (std::size_t a = 0; a < P.size(); ++a) {
    P.inv_mass[a] = 1.0 / P.mass[a];
    P.inv_inertia[a] = 1.0 / P.inertia[a];
  }
  fields_from(j.value("fields", json::array()), P);
}

void write_checkpoint(const std::string& path, const Checkpoint& c) {
  json walls = json::array();
  for (const auto& w : c.state->walls.list)
    walls.push_back({{"name", w.name}, {"offset", w.offset}, {"speed", w.speed},
                     {"normal", w.n}, {"point", w.point}});  // a turned or moved plane
  json j = {{"format", "grainlab-checkpoint-1"},
            {"next_stage", c.next_stage},
            {"mid_stage", c.mid_stage},
            {"stage_step", c.stage_step},
            {"stage_t0", c.stage_t0},
            {"time", c.state->time},
            {"dt", c.state->dt},
            {"step", c.state->step},
            {"particles", particles_json(c.state->particles)},
            {"walls", walls},
            {"metrics", c.state->metrics.values()},
            {"history", c.history},
            {"components", c.components},
            {"config", c.config},
            {"series_rows", c.series_rows},
            {"schedule", c.schedule},
            {"fingerprint", c.fingerprint},
            {"results_run_id", c.results_run_id}};
  write_file_atomic(path, json::to_cbor(j));
}

// Written whole to a temporary, synced, then renamed over `path`: a killed run or a full
// disk leaves the checkpoint of that name from before whole (an ofstream reports a failed
// write only at its close, which nobody checked: a short file was renamed into place).
void write_file_atomic(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  const std::string tmp = path + ".tmp";
  auto fail = [&](const std::string& what, int err, int fd) {
    if (fd >= 0) ::close(fd);
    ::unlink(tmp.c_str());
    throw OutputError(path + ": cannot write the checkpoint (" + what + "): " + std::strerror(err) +
                      "; the checkpoints written before are unchanged. Free space (or raise the quota or the "
                      "file size limit) and resume from the last one");
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("create " + tmp, errno, -1);
  for (std::size_t at = 0; at < bytes.size();) {
    const ssize_t n = ::write(fd, bytes.data() + at, bytes.size() - at);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("write " + tmp, n < 0 ? errno : ENOSPC, fd);
    at += std::size_t(n);
  }
  if (::fsync(fd) != 0) fail("sync " + tmp, errno, fd);
  if (::close(fd) != 0) fail("close " + tmp, errno, -1);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail("rename " + tmp, errno, -1);
}

json read_checkpoint(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path + ": cannot open checkpoint");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(f)), {});
  return parse_checkpoint(bytes, path);
}

json parse_checkpoint(const std::vector<std::uint8_t>& bytes, const std::string& path) {
  json j;
  try {
    j = cbor_to_json(bytes, path);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path + ": not a grainlab checkpoint (" + e.what() + ")");
  }
  if (!j.is_object() || !j.contains("format") || j["format"] != "grainlab-checkpoint-1")
    throw InputError(path + ": not a grainlab checkpoint (format tag missing)");
  return j;
}

void restore_state(const json& j, SimState& s) {
  try {
    restore_state_checked(j, s);
  } catch (const json::exception& e) {  // a missing key or a wrong type: bad input, not a crash
    throw InputError(std::string("checkpoint: ") + e.what() + "; the file is damaged or not from this grainlab");
  }
  for (std::uint16_t m : s.particles.material)
    if (m >= s.materials.names.size())
      throw InputError("checkpoint: a particle has material index " + std::to_string(m) + " of " +
                       std::to_string(s.materials.names.size()) + " materials; resume with the same experiment");
}

void restore_state_checked(const json& j, SimState& s) {
  particles_from(j.at("particles"), s.particles);
  const json& walls = j.at("walls");
  if (walls.size() != s.walls.list.size())
    throw InputError("checkpoint has " + std::to_string(walls.size()) + " walls, the graph " +
                     std::to_string(s.walls.list.size()) + ": resume with the same experiment");
  for (std::size_t k = 0; k < walls.size(); ++k) {
    s.walls.list[k].offset = walls[k].at("offset").get<double>();
    s.walls.list[k].speed = walls[k].at("speed").get<double>();
    // (a checkpoint before planes could move has no normal or point: the graph's hold)
    if (walls[k].contains("normal")) s.walls.list[k].n = walls[k].at("normal").get<std::array<double, 3>>();
    if (walls[k].contains("point")) s.walls.list[k].point = walls[k].at("point").get<std::array<double, 3>>();
  }
  s.time = j.at("time").get<double>();
  if (j.contains("dt")) s.dt = j.at("dt").get<double>();
  check_whole(j.at("step"), "step", 0, 9.2e18);
  s.step = j.at("step").get<std::int64_t>();
  s.metrics.assign(j.at("metrics").get<std::map<std::string, double>>());
}

}  // namespace grainlab::detail
