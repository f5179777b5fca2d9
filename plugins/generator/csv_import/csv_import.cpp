// generator/csv_import: particles from a CSV state, one particle a row:
// id,x,y,z,radius,density,vx,vy,vz,wx,wy,wz (the format of apps/bench/settled_18k.csv),
// and optionally a material column naming each row's material.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <iterator>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "grainlab/errors.hpp"
#include "grainlab/number_text.hpp"
#include "grainlab/plugin.hpp"

namespace {

using namespace grainlab;

// A decimal number, the whole cell, finite: "0.0125abc", "0x1p-7", "nan" and "inf" are
// refused where strtod would read a prefix, a hex float or a non-finite value. `where`
// names the cell, built only for the message.
template <class Where>
double number(std::string_view cell, const Where& where) {
  double x = 0;
  const char* b = cell.data();
  const char* e = b + cell.size();
  if (b != e && *b == '+') ++b;  // from_chars takes no leading '+'
  const auto r = std::from_chars(b, e, x, std::chars_format::general);
  if (cell.empty() || r.ec != std::errc() || r.ptr != e || !std::isfinite(x))
    throw InputError(where() + " is not a finite decimal number ('" + std::string(cell) + "')");
  return x;
}

// The cells of a line split at commas, as std::getline would give them (a trailing comma
// adds no empty cell), each without trailing '\r' or ' ' and leading ' '; at most `max`.
void split_cells(std::string_view line, std::size_t max, std::vector<std::string_view>& cells) {
  cells.clear();
  std::size_t p = 0;
  while (p < line.size() && cells.size() < max) {
    const std::size_t q = std::min(line.find(',', p), line.size());
    std::string_view c = line.substr(p, q - p);
    while (!c.empty() && (c.back() == '\r' || c.back() == ' ')) c.remove_suffix(1);
    while (!c.empty() && c.front() == ' ') c.remove_prefix(1);
    cells.push_back(c);
    p = q + 1;
  }
}

class CsvImport : public Generator {
 public:
  void setup(Setup& s) override {
    file_ = s.params.str("file");
    material_ = s.params.str("material");
    ptr_ = s.params.pointer();
    check_walls_ = s.params.flag("check_inside_walls");
  }

  // The whole file is read at once and parsed in place (a stream and a string per line
  // and per cell took 40 ms for the bench's 18,000 rows, a fifth of a run's start).
  void generate(SimState& s) override {
    const int mat = s.materials.index(material_);
    std::ifstream in(file_, std::ios::binary);
    if (!in) throw InputError(ptr_ + "/file: cannot open '" + file_ + "' (relative paths are taken from the current directory)");
    const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    std::string_view rest = text;
    auto next_line = [&](std::string_view& line) {
      if (rest.empty()) return false;
      const std::size_t e = std::min(rest.find('\n'), rest.size());
      line = rest.substr(0, e);
      rest.remove_prefix(std::min(e + 1, rest.size()));
      return true;
    };
    std::string_view line;
    next_line(line);
    const std::vector<std::string> need = {"id", "x", "y", "z", "radius", "density",
                                           "vx", "vy", "vz", "wx", "wy", "wz"};
    std::map<std::string, std::size_t> col;
    {
      std::size_t k = 0;
      for (std::size_t p = 0; p < line.size(); ++k) {  // header names keep leading spaces
        const std::size_t q = std::min(line.find(',', p), line.size());
        std::string h(line.substr(p, q - p));
        while (!h.empty() && (h.back() == '\r' || h.back() == ' ')) h.pop_back();
        col[h] = k;
        p = q + 1;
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
    const std::size_t material_col = per_row_material ? col["material"] : ~std::size_t(0);
    if (mat < 0 && !per_row_material)
      throw InputError(ptr_ + "/material: unknown material '" + material_ + "'");
    std::vector<std::size_t> at;  // the needed columns' places, in the order of `need`
    for (const auto& n : need) at.push_back(col[n]);
    const std::size_t ncols = col.size();
    std::vector<double> v(ncols);
    const std::size_t rows = std::size_t(std::count(text.begin(), text.end(), '\n')) + 1;
    std::unordered_map<std::int64_t, std::size_t> seen;  // id -> line
    seen.reserve(rows);
    s.particles.reserve(s.particles.size() + rows);
    std::vector<std::string_view> cells;
    std::size_t lineno = 1, added = 0;
    while (next_line(line)) {
      ++lineno;
      if (line.empty() || line == "\r") continue;
      auto where = [&] { return file_ + ":" + std::to_string(lineno); };
      split_cells(line, ncols, cells);
      int row_mat = mat;
      for (std::size_t k = 0; k < cells.size(); ++k) {
        if (k == material_col) {
          row_mat = s.materials.index(std::string(cells[k]));
          if (row_mat < 0)
            throw InputError(where() + ": column " + std::to_string(k + 1) + ": unknown material '" +
                             std::string(cells[k]) + "'");
          v[k] = row_mat;
          continue;
        }
        v[k] = number(cells[k], [&] { return where() + ": column " + std::to_string(k + 1); });
      }
      if (cells.size() < ncols)
        throw InputError(where() + ": " + std::to_string(cells.size()) + " values, expected " + std::to_string(ncols));
      const double idv = v[at[0]], x = v[at[1]], y = v[at[2]], z = v[at[3]], radius = v[at[4]],
                   density = v[at[5]];
      if (idv != std::floor(idv) || std::abs(idv) > 9e15)
        throw InputError(where() + ": id " + number_text(idv) + " is not a whole number");
      const auto id = static_cast<std::int64_t>(idv);
      if (auto [it, fresh] = seen.emplace(id, lineno); !fresh)
        throw InputError(where() + ": duplicate id " + std::to_string(id) + " (also on line " +
                         std::to_string(it->second) + "); every particle needs its own id");
      if (!(radius > 0) || !(density > 0))
        throw InputError(where() + ": radius and density must be > 0");
      if (check_walls_)
        for (const auto& w : s.walls.list) {
          const double d = w.n[0] * x + w.n[1] * y + w.n[2] * z - w.offset;
          if (d < 0)
            throw InputError(where() + ": particle " + std::to_string(id) + " lies outside wall '" + w.name + "' (by " +
                             number_text(-d) + " m); move the walls or fix the file");
        }
      s.particles.add(id, x, y, z, radius, density, static_cast<std::uint16_t>(row_mat),
                      v[at[6]], v[at[7]], v[at[8]], v[at[9]], v[at[10]], v[at[11]]);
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
