#include <valsalva/base/exceptions.h>
#include <valsalva/io/state_archive.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace valsalva::io
{
  using namespace dealii;

  void StateArchive::set(const std::string &key, const std::vector<double> &values)
  {
    Assert(key.find('\t') == std::string::npos && key.find('\n') == std::string::npos, ExcInternalError());
    numbers_[key] = values;
  }

  void StateArchive::set_text(const std::string &key, const std::string &value)
  {
    Assert(value.find('\n') == std::string::npos, ExcInternalError());
    texts_[key] = value;
  }

  bool StateArchive::has(const std::string &key) const
  {
    return numbers_.count(key) == 1 || texts_.count(key) == 1;
  }

  const std::vector<double> &StateArchive::get(const std::string &key) const
  {
    const auto it = numbers_.find(key);
    AssertThrow(it != numbers_.end(),
                ExcSceneError("The checkpoint state <" + origin_ + "> has no entry <" + key +
                              ">: it was written by another version of Valsalva or for another scene."));
    return it->second;
  }

  double StateArchive::get_scalar(const std::string &key) const
  {
    const auto &values = get(key);
    AssertThrow(values.size() == 1, ExcSceneError("The checkpoint state <" + origin_ + "> entry <" + key +
                                                  "> should hold one number, not " + std::to_string(values.size()) + "."));
    return values[0];
  }

  unsigned int StateArchive::get_count(const std::string &key) const
  {
    const double value = get_scalar(key);
    AssertThrow(value >= 0 && value == std::floor(value),
                ExcSceneError("The checkpoint state <" + origin_ + "> entry <" + key + "> should be a count."));
    return static_cast<unsigned int>(value);
  }

  const std::string &StateArchive::text(const std::string &key) const
  {
    const auto it = texts_.find(key);
    AssertThrow(it != texts_.end(), ExcSceneError("The checkpoint state <" + origin_ + "> has no entry <" + key + ">."));
    return it->second;
  }

  void StateArchive::write(const std::string &filename) const
  {
    std::ofstream out(filename);
    AssertThrow(out.good(), ExcSceneError("Cannot write the checkpoint state <" + filename + ">."));
    out << "valsalva-state 1\n" << std::setprecision(17);
    for (const auto &[key, value] : texts_)
      out << "text\t" << key << '\t' << value << '\n';
    for (const auto &[key, values] : numbers_)
      {
        out << "number\t" << key << '\t' << values.size();
        for (const double v : values)
          out << ' ' << v;
        out << '\n';
      }
    out << "end\n";
    out.flush();
    AssertThrow(out.good(), ExcSceneError("Writing the checkpoint state <" + filename + "> failed (disk full?)."));
  }

  StateArchive StateArchive::read(const std::string &filename)
  {
    std::ifstream in(filename);
    AssertThrow(in.good(), ExcSceneError("The checkpoint state <" + filename + "> does not exist or cannot be read."));
    StateArchive archive;
    archive.origin_ = filename;
    std::string  line;
    unsigned int number = 0;
    auto corrupt = [&](const std::string &why) {
      return ExcSceneError("The checkpoint state <" + filename + "> is corrupt at line " + std::to_string(number) + ": " +
                           why + ". Restart from an earlier checkpoint.");
    };
    {
      // A file cut off while being written lacks its last line.
      std::ostringstream whole;
      whole << in.rdbuf();
      const std::string text = whole.str();
      AssertThrow(text.size() >= 5 && text.compare(text.size() - 5, 5, "\nend\n") == 0,
                  ExcSceneError("The checkpoint state <" + filename + "> is corrupt: the file ends before its <end> "
                                "line (it was cut off while being written). Restart from an earlier checkpoint."));
      in.clear();
      in.seekg(0);
    }
    std::getline(in, line);
    ++number;
    AssertThrow(line == "valsalva-state 1", corrupt("it does not start with <valsalva-state 1>"));
    bool ended = false;
    while (std::getline(in, line))
      {
        ++number;
        if (line == "end")
          {
            ended = true;
            break;
          }
        const auto tab1 = line.find('\t'), tab2 = line.find('\t', tab1 + 1);
        AssertThrow(tab1 != std::string::npos && tab2 != std::string::npos, corrupt("expected <kind> TAB <key> TAB <value>"));
        const std::string kind = line.substr(0, tab1), key = line.substr(tab1 + 1, tab2 - tab1 - 1);
        const std::string rest = line.substr(tab2 + 1);
        if (kind == "text")
          archive.texts_[key] = rest;
        else if (kind == "number")
          {
            // strtod reads what << wrote, including inf and nan.
            const char *p   = rest.c_str();
            char       *end = nullptr;
            const long  n   = std::strtol(p, &end, 10);
            AssertThrow(end != p && n >= 0, corrupt("the count of <" + key + "> is missing"));
            std::vector<double> values(n);
            for (long i = 0; i < n; ++i)
              {
                p         = end;
                values[i] = std::strtod(p, &end);
                AssertThrow(end != p, corrupt("<" + key + "> has fewer than " + std::to_string(n) + " numbers"));
              }
            archive.numbers_[key] = std::move(values);
          }
        else
          AssertThrow(false, corrupt("unknown kind <" + kind + ">"));
      }
    AssertThrow(ended, corrupt("the file ends before its <end> line (it was cut off while being written)"));
    return archive;
  }
} // namespace valsalva::io
