// generator/csv_import: particles from a CSV state, one particle a row:
// id,x,y,z,radius,density,vx,vy,vz,wx,wy,wz (the format of apps/bench/settled_18k.csv),
// and optionally a material column naming each row's material.
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "grainlab/errors.hpp"
#include "grainlab/number_text.hpp"
#include "grainlab/plugin.hpp"

namespace {

using namespace grainlab;

// A decimal number, the whole cell, finite: "0.0125abc", "0x1p-7", "nan" and "inf" are
// refused where strtod would read a prefix, a hex float or a non-finite value.
double number(const std::string& cell, const std::string& where) {
  double x = 0;
  const char* b = cell.data();
  const char* e = b + cell.size();
  if (b != e && *b == '+') ++b;  // from_chars takes no leading '+'
  const auto r = std::from_chars(b, e, x, std::chars_format::general);
  if (cell.empty() || r.ec != std::errc() || r.ptr != e || !std::isfinite(x))
    throw InputError(where + " is not a finite decimal number ('" + cell + "')");
  return x;
}

class CsvImport : public Generator {
 public:
  void setup(Setup& s) override {
    file_ = s.params.str("file");
    material_ = s.params.str("material");
    ptr_ = s.params.pointer();
    check_walls_ = s.params.flag("check_inside_walls");
  }

  void generate(SimState& s) override {
    const int mat = s.materials.index(material_);
    std::ifstream in(file_);
    if (!in) throw InputError(ptr_ + "/file: cannot open '" + file_ + "' (relative paths are taken from the current directory)");
    std::string line;
    std::getline(in, line);
    const std::vector<std::string> need = {"id", "x", "y", "z", "radius", "density",
                                           "vx", "vy", "vz", "wx", "wy", "wz"};
    std::map<std::string, std::size_t> col;
    {
      std::stringstream ss(line);
      std::string h;
      for (std::size_t k = 0; std::getline(ss, h, ','); ++k) {
        while (!h.empty() && (h.back() == '\r' || h.back() == ' ')) h.pop_back();
        col[h] = k;
      }
    }
    std::string missing;
    for (const auto& n : need)
      if (!col.count(n)) missing += (missing.empty() ? "" : ", ") + n;
    if (!missing.empty())
      throw InputError(file_ + ":1: missing column(s) " + missing + "; the header must name " +
                       "id,x,y,z,radius,density,vx,vy,vz,wx,wy,wz");
    // An optional `material` column names each row's material (else the `material` param).
    const bool per_row_material = col.count("material") > 0;
    if (mat < 0 && !per_row_material)
      throw InputError(ptr_ + "/material: unknown material '" + material_ + "'");
    std::vector<double> v(col.size());
    std::map<std::int64_t, std::size_t> seen;  // id -> line
    std::size_t lineno = 1, added = 0;
    while (std::getline(in, line)) {
      ++lineno;
      if (line.empty() || line == "\r") continue;
      const std::string where = file_ + ":" + std::to_string(lineno);
      std::stringstream ss(line);
      std::string cell;
      std::size_t k = 0;
      int row_mat = mat;
      for (; std::getline(ss, cell, ',') && k < v.size(); ++k) {
        while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
        while (!cell.empty() && cell.front() == ' ') cell.erase(cell.begin());
        if (per_row_material && k == col["material"]) {
          row_mat = s.materials.index(cell);
          if (row_mat < 0) throw InputError(where + ": column " + std::to_string(k + 1) + ": unknown material '" + cell + "'");
          v[k] = row_mat;
          continue;
        }
        v[k] = number(cell, where + ": column " + std::to_string(k + 1));
      }
      if (k < v.size())
        throw InputError(where + ": " + std::to_string(k) + " values, expected " + std::to_string(v.size()));
      auto g = [&](const char* n) { return v[col[n]]; };
      const double idv = g("id");
      if (idv != std::floor(idv) || std::abs(idv) > 9e15)
        throw InputError(where + ": id " + number_text(idv) + " is not a whole number");
      const auto id = static_cast<std::int64_t>(idv);
      if (auto [it, fresh] = seen.emplace(id, lineno); !fresh)
        throw InputError(where + ": duplicate id " + std::to_string(id) + " (also on line " +
                         std::to_string(it->second) + "); every particle needs its own id");
      if (!(g("radius") > 0) || !(g("density") > 0))
        throw InputError(where + ": radius and density must be > 0");
      if (check_walls_)
        for (const auto& w : s.walls.list) {
          const double d = w.n[0] * g("x") + w.n[1] * g("y") + w.n[2] * g("z") - w.offset;
          if (d < 0)
            throw InputError(where + ": particle " + std::to_string(id) + " lies outside wall '" + w.name + "' (by " +
                             number_text(-d) + " m); move the walls or fix the file");
        }
      s.particles.add(id, g("x"), g("y"), g("z"), g("radius"), g("density"), static_cast<std::uint16_t>(row_mat),
                      g("vx"), g("vy"), g("vz"), g("wx"), g("wy"), g("wz"));
      ++added;
    }
    if (added == 0) throw InputError(file_ + ": no particles");
  }

 private:
  std::string file_, material_, ptr_;
  bool check_walls_ = true;
};

PluginInfo info() {
  return make_plugin<CsvImport>(
      "generator/csv_import", "1.0",
      "Reads particles from a CSV file with columns id,x,y,z,radius,density,vx,vy,vz,wx,wy,wz "
      "(decimal numbers, whole unique ids) and an optional material column (material names).",
      {P("file", ParamType::String, "", "path of the CSV file (relative to the current directory)"),
       P("material", ParamType::String, "", "material of every particle (of the rows, when the file has a material column: unused)").def("sand"),
       P("check_inside_walls", ParamType::Bool, "", "refuse particles whose centre lies outside a wall").def(true)});
}

}  // namespace

GRAINLAB_PLUGIN(info)
