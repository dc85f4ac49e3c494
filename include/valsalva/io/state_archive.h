#pragma once
/**
 * The small part of a checkpoint: named lists of numbers and named texts, written as plain
 * text with 17 significant digits so that every double reads back bit for bit. The large
 * part (the Eulerian mesh and fields) goes through deal.II's own serialization next to it.
 *
 *   number <TAB> key <TAB> v1 v2 ...
 *   text   <TAB> key <TAB> value
 *
 * The last line is "end", so that a truncated file is recognised as such.
 */
#include <map>
#include <string>
#include <vector>

namespace valsalva::io
{
  class StateArchive
  {
  public:
    void set(const std::string &key, const std::vector<double> &values);
    void set(const std::string &key, const double value) { set(key, std::vector<double>{value}); }
    void set_text(const std::string &key, const std::string &value);

    bool has(const std::string &key) const;
    /// The numbers under @p key; throws naming the key and the archive's file if absent.
    const std::vector<double> &get(const std::string &key) const;
    double                     get_scalar(const std::string &key) const;
    unsigned int               get_count(const std::string &key) const;
    const std::string         &text(const std::string &key) const;

    /// Writes the archive to @p filename (the caller decides which rank writes).
    void write(const std::string &filename) const;
    /// Reads an archive written by write(); throws naming the file and line if it is corrupt.
    static StateArchive read(const std::string &filename);

  private:
    std::string                                origin_ = "(in memory)";
    std::map<std::string, std::vector<double>> numbers_;
    std::map<std::string, std::string>         texts_;
  };
} // namespace valsalva::io
