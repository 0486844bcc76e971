// sss_sphere: the profile, lit and mc commands of sss-explorer as Python functions. Keyword
// arguments become the command line's argument vector, and the command's own table
// function (viewer/cli/command_tables.h) computes the result: the same validation, the same
// numbers as the CSV, returned as numpy arrays.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cctype>
#include <cstdint>
#include <condition_variable>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli/arguments.h"
#include "cli/command_support.h"
#include "cli/command_tables.h"
#include "cli/commands.h"
#include "parameter_error.h"

namespace py = pybind11;
using namespace sss;
using namespace sss::cli;

namespace {

struct Command {
  const char* name;
  TableFunction table;
  const std::vector<std::string>& (*options)();
};

std::string keyword(const std::string& option) {  // "max-distance" -> "max_distance"
  std::string k = option;
  std::replace(k.begin(), k.end(), '-', '_');
  return k;
}

[[noreturn]] void type_error(const std::string& message) {
  throw py::type_error(message);
}

// One value: str as it is, an int as its digits, a float in its shortest form.
std::string scalar_text(py::handle v, const std::string& where) {
  if (py::isinstance<py::array>(v)) return scalar_text(v.attr("item")(), where);  // 0-d
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (PyBool_Check(v.ptr())) type_error(where + " must be a number or a string, not bool");
  if (PyFloat_Check(v.ptr())) return csv_number(PyFloat_AsDouble(v.ptr()));  // shortest, exact
  if (PyIndex_Check(v.ptr())) {
    const auto i = py::reinterpret_steal<py::object>(PyNumber_Index(v.ptr()));
    if (!i) throw py::error_already_set();
    return py::str(i);
  }
  if (py::hasattr(v, "__float__")) return csv_number(py::float_(py::reinterpret_borrow<py::object>(v)));
  type_error(where + " must be a number or a string, not " +
             std::string(py::str(py::type::handle_of(v).attr("__name__"))));
}

// A keyword's value as the command line's text: lists, tuples and arrays comma-joined.
std::string option_text(py::handle v, const std::string& where) {
  if (py::isinstance<py::array>(v)) {
    const int dims = py::reinterpret_borrow<py::array>(v).ndim();
    if (dims > 1) type_error(where + " must be one-dimensional");
    if (dims == 0) return scalar_text(v, where);
  } else if (py::isinstance<py::str>(v) || !py::isinstance<py::iterable>(v)) {
    return scalar_text(v, where);
  }
  std::string text;
  bool first = true;
  for (py::handle item : v) {
    if (!py::isinstance<py::str>(item) && py::isinstance<py::iterable>(item))
      type_error(where + " must be a flat list");
    text += (first ? "" : ",") + scalar_text(item, where);
    first = false;
  }
  return text;
}

// kwargs -> ["--sigma-s", "1", ...] in the caller's order; None leaves an option out.
std::vector<std::string> command_line(const Command& c, const py::kwargs& kwargs) {
  std::vector<std::string> args;
  const std::vector<std::string>& options = c.options();
  const std::vector<std::string> flags = table_flags(options);
  for (const auto& [name, value] : kwargs) {
    const std::string kw = name.cast<std::string>();
    // A flag of the command line (single_scattering=True) is a bool keyword.
    const auto flag = std::find_if(flags.begin(), flags.end(), [&](const std::string& f) {
      return f != "help" && keyword(f) == kw;
    });
    if (flag != flags.end()) {
      if (value.is_none()) continue;
      if (!py::isinstance<py::bool_>(value))
        type_error(std::string(c.name) + "(): " + kw + " takes True or False");
      if (value.cast<bool>()) args.push_back("--" + *flag);
      continue;
    }
    const auto it = std::find_if(options.begin(), options.end(),
                                 [&](const std::string& o) { return keyword(o) == kw; });
    if (it == options.end()) {
      std::string known;
      for (const std::string& o : options) known += (known.empty() ? "" : ", ") + keyword(o);
      for (const std::string& f : flags)
        if (f != "help") known += ", " + keyword(f);
      type_error(std::string(c.name) + "() got an unexpected keyword argument '" + kw +
                 "' (keywords: " + known + ")");
    }
    if (value.is_none()) continue;
    args.push_back("--" + *it);
    args.push_back(option_text(value, std::string(c.name) + "(): " + kw));
  }
  return args;
}

// The command line's messages with its options ("--max-distance") as keywords ("max_distance").
std::string with_keywords(std::string message, const Command& c) {
  std::vector<std::string> options = c.options();
  std::sort(options.begin(), options.end(),
            [](const std::string& a, const std::string& b) { return a.size() > b.size(); });
  for (const std::string& o : options) {
    const std::string flag = "--" + o;
    for (std::size_t at = message.find(flag); at != std::string::npos;
         at = message.find(flag, at)) {
      const std::size_t end = at + flag.size();
      if (end < message.size() && (std::isalnum(static_cast<unsigned char>(message[end])) ||
                                   message[end] == '-')) {
        at = end;  // a longer option
        continue;
      }
      message.replace(at, flag.size(), keyword(o));
    }
  }
  return message;
}

PyObject* parameter_error_type = nullptr;  // sss_sphere.ParameterError, a ValueError (never freed)

[[noreturn]] void raise_parameter_error(const ParameterError& e, const Command& c) {
  const std::string kw = keyword(option_for(e.parameter()).substr(2));
  const std::string message = std::string(c.name) + "(): " + e.what() + " (" + kw + ")";
  py::object error = py::reinterpret_borrow<py::object>(parameter_error_type)(message);
  error.attr("parameter") = kw;
  error.attr("value") = e.value();
  error.attr("valid_range") = e.valid_range();
  PyErr_SetObject(parameter_error_type, error.ptr());
  throw py::error_already_set();
}

// Runs the command's table function on a worker thread while this one waits without the GIL, every 50 ms
// taking it to let Python handle signals: on Ctrl+C the cancel flag stops the computation
// at its next check (mc: between chunks of 4096 photons on the CPU, between launches on
// OpenCL; profile, lit: between blocks of series terms), and KeyboardInterrupt is raised.
CommandTable run_interruptible(const Command& c, const std::vector<std::string>& args,
                               std::string& log_text) {
  std::atomic<bool> cancel{false};
  std::mutex mutex;
  std::condition_variable finished;
  bool done = false;
  CommandTable table;
  std::exception_ptr error;
  std::ostringstream log;
  std::thread worker([&] {
    try {
      const Arguments a(args, c.options(), table_flags(c.options()));
      TableContext context;
      context.log = &log;
      context.cancel = &cancel;
      table = c.table(args, a, context);
    } catch (...) {
      error = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mutex);
    done = true;
    finished.notify_all();
  });
  bool interrupted = false;
  for (;;) {
    {
      py::gil_scoped_release release;
      std::unique_lock<std::mutex> lock(mutex);
      if (finished.wait_for(lock, std::chrono::milliseconds(50), [&] { return done; })) break;
    }
    if (PyErr_CheckSignals() != 0) {  // the handler's exception is now set
      interrupted = true;
      cancel = true;
      break;
    }
  }
  {
    py::gil_scoped_release release;
    worker.join();
  }
  if (interrupted) throw py::error_already_set();
  log_text = log.str();
  if (error) {
    try {
      std::rethrow_exception(error);
    } catch (const UsageError& e) {
      throw py::value_error(std::string(c.name) + "(): " + with_keywords(e.what(), c));
    } catch (const ParameterError& e) {
      raise_parameter_error(e, c);
    } catch (const ComputationError& e) {
      throw std::runtime_error(std::string(c.name) + "(): " + e.what());
    }
  }
  return table;
}

py::object number_or_text(const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (end != begin && *end == '\0') return py::float_(v);
  return py::str(text);
}

// The name=value pairs of a '#' line: a name of letters, digits, '_' and "'" (from a letter
// or '_'), a value up to a blank, ',', ';', '(' or ')'.
std::vector<std::pair<std::string, std::string>> name_values(const std::string& text) {
  auto in_name = [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '\'';
  };
  std::vector<std::pair<std::string, std::string>> out;
  for (std::size_t eq = text.find('='); eq != std::string::npos; eq = text.find('=', eq + 1)) {
    std::size_t begin = eq;
    while (begin > 0 && in_name(text[begin - 1])) --begin;
    while (begin < eq && !(std::isalpha(static_cast<unsigned char>(text[begin])) || text[begin] == '_'))
      ++begin;
    const std::size_t end = text.find_first_of(" \t,;()", eq + 1);
    const std::size_t stop = end == std::string::npos ? text.size() : end;
    if (begin < eq && stop > eq + 1)
      out.emplace_back(text.substr(begin, eq - begin), text.substr(eq + 1, stop - eq - 1));
  }
  return out;
}

// meta[key] = {"text": line, name: value for each name=value in it (numbers where numeric),
// and the numbers the command gives at full precision}; meta["lines"]: the '#' lines.
py::dict metadata(const CommandTable& t, const std::string& log_text) {
  py::dict meta;
  py::list lines;
  for (const MetaLine& m : t.meta) {
    lines.append("# " + m.text);
    py::dict entry;
    entry["text"] = m.text;
    if (m.key != "command")  // the command line's own --name=value are not metadata
      for (const auto& [name, value] : name_values(m.text))
        entry[py::str(name)] = number_or_text(value);
    for (const auto& [name, value] : m.values) entry[py::str(name)] = value;
    meta[py::str(m.key)] = entry;
  }
  meta["lines"] = lines;
  meta["log"] = log_text;
  return meta;
}

// Words as a numpy array of str, written directly: np.array(list) takes 0.4 ms per 1000.
py::array text_array(const std::vector<std::string>& words) {
  std::size_t width = 1;
  for (const std::string& w : words) width = std::max(width, w.size());
  py::array a(py::dtype("<U" + std::to_string(width)),
              std::vector<py::ssize_t>{static_cast<py::ssize_t>(words.size())});
  auto* out = static_cast<std::uint32_t*>(a.mutable_data());  // UCS-4
  std::fill(out, out + width * words.size(), 0u);
  for (std::size_t i = 0; i < words.size(); ++i)
    for (std::size_t k = 0; k < words[i].size(); ++k)  // ok, below_error: ASCII
      out[i * width + k] = static_cast<unsigned char>(words[i][k]);
  return a;
}

py::dict call(const Command& c, const py::kwargs& kwargs) {
  const std::vector<std::string> args = command_line(c, kwargs);
  std::string log_text;
  const CommandTable t = run_interruptible(c, args, log_text);
  // The command line's stderr is in meta["log"]; its OpenCL fallback is a warning too.
  if (t.fell_back && PyErr_WarnEx(PyExc_RuntimeWarning, log_text.c_str(), 2) != 0)
    throw py::error_already_set();
  py::dict result;
  for (const TableColumn& col : t.columns) {
    if (col.is_text)
      result[py::str(col.name)] = text_array(col.texts);
    else
      result[py::str(col.name)] =
          py::array_t<double>(static_cast<py::ssize_t>(col.numbers.size()), col.numbers.data());
  }
  result["meta"] = metadata(t, log_text);
  return result;
}

const Command kProfile{"profile", profile_table, profile_options};
const Command kLit{"lit", lit_table, lit_options};
const Command kMc{"mc", mc_table, mc_options};
const Command kCurvature{"curvature-table", curvature_table_table, curvature_table_options};

std::string doc(const Command& c, const char* help, const char* example) {
  std::string keywords;
  for (const std::string& o : c.options()) keywords += (keywords.empty() ? "" : ", ") + keyword(o);
  for (const std::string& f : table_flags(c.options()))
    if (f != "help") keywords += ", " + keyword(f) + " (True/False)";
  return "`sss-explorer " + std::string(c.name) + "` as a function. Keywords are the command line's options "
         "with '-' as '_': " + keywords + ". Numbers are passed in their shortest exact form, "
         "lists and arrays comma-joined, None leaves an option out.\n\n"
         "Returns a dict of the CSV's columns (numpy float64 arrays; exact_status a numpy "
         "array of str) and 'meta': a dict keyed by the '#' lines' labels, each "
         "{'text': line, name: value for its name=value pairs, numbers where numeric}, with "
         "'lines' (the '#' lines as printed) and 'log' (what the command line prints on stderr: "
         "OpenCL build options, the reason for a fallback to the CPU, which is also issued as a "
         "RuntimeWarning).\n\n"
         "Raises ParameterError (a ValueError) or ValueError for invalid input, naming the "
         "keyword, its value and the valid range; TypeError for an unknown keyword; "
         "RuntimeError when the computation fails; KeyboardInterrupt on Ctrl+C. The GIL is "
         "released while it computes.\n\nExample:\n    " + example +
         "\n\nThe command line's manual:\n\n" + help;
}

}  // namespace

PYBIND11_MODULE(sss_sphere, m) {
  m.doc() =
      "Exact diffusion reflectance of translucent spheres (arXiv 1010.2623) beside the dipole "
      "and renderer models, and Monte Carlo photon transport: the profile, lit and mc "
      "commands of sss-explorer as functions returning numpy arrays, computed by the same "
      "code as the command line's CSV (the same validation, bit-identical numbers).\n\n"
      "    import sss_sphere\n"
      "    r = sss_sphere.profile(material='Skin1', radius=10, samples=64, max_distance=20)\n"
      "    r['distance_mm'], r['exact'], r['dipole'], r['meta']['derived']['z0']\n";
  m.attr("__version__") = SSS_VERSION;
  parameter_error_type = PyErr_NewExceptionWithDoc("sss_sphere.ParameterError",
                                "A parameter outside its valid range: a ValueError with "
                                "attributes parameter (the keyword), value and valid_range.",
                                PyExc_ValueError, nullptr);
  if (!parameter_error_type) throw py::error_already_set();
  m.attr("ParameterError") = py::handle(parameter_error_type);
  m.def("profile", [](py::kwargs kw) { return call(kProfile, kw); },
        doc(kProfile, kProfileHelp,
            "sss_sphere.profile(material='Skin1', radius=10, distances=[0, 1, 2], models='all')")
            .c_str());
  m.def("lit", [](py::kwargs kw) { return call(kLit, kw); },
        doc(kLit, kLitHelp, "sss_sphere.lit(sigma_s=1, sigma_a=0.01, radius=5, samples=19)")
            .c_str());
  m.def("curvature_table", [](py::kwargs kw) { return call(kCurvature, kw); },
        doc(kCurvature, kCurvatureTableHelp,
            "sss_sphere.curvature_table(material='Skin1', model='best', distances=32, curvatures=9)")
            .c_str());
  m.def("mc", [](py::kwargs kw) { return call(kMc, kw); },
        doc(kMc, kMcHelp,
            "sss_sphere.mc(sigma_s=1, sigma_a=0.01, radius=5, photons=1e5, samples=10, "
            "max_distance=10, seed=7)")
            .c_str());
}
