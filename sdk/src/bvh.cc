// BVH files: an exact reader and writer; BVH skeleton ↔ CharacterModel with Euler joints; Euler ↔
// quaternion joints; LoadCharacter.
//
// Numbers are read with std::from_chars and written with the fewest significant digits that read
// back to the same double, both locale-independent, so a read → write → read cycle is bit-exact.
#include "choreo/sdk/bvh.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "choreo/sdk/host.h"
#include "number_text.h"

namespace choreo::sdk {

namespace {

using detail::Num;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kRadToDeg = 180.0 / kPi;
// The smallest bone radius, and the sphere a body without any bone gets, m.
constexpr double kMinRadius = 0.02;

constexpr const char* kChannelNames[] = {"Xposition", "Yposition", "Zposition",
                                         "Xrotation", "Yrotation", "Zrotation"};

const char* ChannelName(BvhChannel c) { return kChannelNames[static_cast<int>(c)]; }
bool IsRotation(BvhChannel c) { return static_cast<int>(c) >= 3; }
int ChannelAxis(BvhChannel c) { return static_cast<int>(c) % 3; }

std::string ChannelList(const std::vector<BvhChannel>& channels) {
  std::string s;
  for (BvhChannel c : channels) s += (s.empty() ? "" : " ") + std::string(ChannelName(c));
  return s.empty() ? "none" : s;
}

bool EqualsIgnoreCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i]))) {
      return false;
    }
  }
  return true;
}

// Exporters differ in the case of channel names ("XROTATION"); the meaning does not.
bool ParseChannelName(std::string_view s, BvhChannel* out) {
  for (int c = 0; c < 6; ++c) {
    if (EqualsIgnoreCase(s, kChannelNames[c])) {
      *out = static_cast<BvhChannel>(c);
      return true;
    }
  }
  return false;
}

// The shortest text that reads back (with from_chars or strtod) to exactly `x`: std::to_chars
// without a precision gives the fewest significant digits that round-trip (the %.*g search for
// precision 1..17, done by the library), in fixed or exponent form, whichever is shorter ("90",
// not "9e+01"). Locale-independent, unlike printf.
std::string FormatShortest(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), x);
  return std::string(buf, r.ptr);
}

std::string Vec(const Eigen::Vector3d& v) {
  return "(" + Num(v.x()) + ", " + Num(v.y()) + ", " + Num(v.z()) + ")";
}

// ---------------------------------------------------------------------------------------------
// Reading

struct Token {
  std::string_view text;
  int line = 0;
};

class BvhParser {
 public:
  BvhParser(std::string_view text, std::string_view source) : source_(source) { Tokenize(text); }

  Result<BvhFile> Parse() {
    if (Status s = ExpectKeyword("HIERARCHY", "at the start of a BVH file"); !s.ok()) return s;
    if (AtEnd() || Peek().text != "ROOT") {
      return Fail(Line(), "expected ROOT after HIERARCHY, found " + Found());
    }
    while (!AtEnd() && Peek().text == "ROOT") {
      if (Status s = ReadJoint(-1); !s.ok()) return s;
    }
    if (AtEnd()) {
      return Fail(Line(),
                  "the file ends after the hierarchy; expected MOTION, Frames: and Frame Time:");
    }
    if (Peek().text == "}") {
      return Fail(Line(), "found '}' with no open ROOT or JOINT; the braces are unbalanced");
    }
    if (Status s = ExpectKeyword("MOTION", "after the hierarchy (or another ROOT)"); !s.ok())
      return s;
    return ReadMotion();
  }

 private:
  void Tokenize(std::string_view text) {
    if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // a UTF-8 byte order mark
    int line = 1;
    size_t i = 0;
    // about one token per 8 characters in a motion capture's frames
    tokens_.reserve(text.size() / 8 + 16);
    auto space = [](char c) {
      return c == ' ' || c == '\n' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
    };
    while (i < text.size()) {
      const char c = text[i];
      if (c == '\n') {
        ++line;
        ++i;
      } else if (c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f') {
        ++i;
      } else if (c == '{' || c == '}') {  // a brace is a token even when glued to a word
        tokens_.push_back({text.substr(i, 1), line});
        ++i;
      } else {
        const size_t start = i;
        while (i < text.size() && !space(text[i]) && text[i] != '{' && text[i] != '}') {
          ++i;
        }
        tokens_.push_back({text.substr(start, i - start), line});
      }
    }
    // the last line of the file, for "the file ends" messages
    last_line_ = (!text.empty() && text.back() == '\n') ? line - 1 : line;
    if (last_line_ < 1) last_line_ = 1;
  }

  bool AtEnd() const { return pos_ >= tokens_.size(); }
  const Token& Peek() const { return tokens_[pos_]; }
  const Token& Next() { return tokens_[pos_++]; }
  int Line() const { return AtEnd() ? last_line_ : Peek().line; }
  std::string Found() const {
    return AtEnd() ? "the end of the file" : "'" + std::string(Peek().text) + "'";
  }

  Status Fail(int line, const std::string& what) const {
    return Status::Error(std::string(source_) + ":" + std::to_string(line) + ": " + what);
  }

  Status ExpectKeyword(std::string_view keyword, std::string_view where) {
    if (AtEnd() || Peek().text != keyword) {
      return Fail(Line(), "expected " + std::string(keyword) + " " + std::string(where) +
                              ", found " + Found());
    }
    ++pos_;
    return Status::Ok();
  }

  // A decimal number: digits, sign, point and exponent only, so "nan", "inf" and hexadecimal are
  // refused, and the whole token must be used ("1.2.3" is not 1.2).
  Status ReadNumber(const std::string& what, double* out) {
    return ReadNumberOf([&] { return what; }, out);
  }
  // The same, the description made only for a message: a capture's frames hold hundreds of
  // thousands of numbers, and building each one's text and error beforehand took half the time
  // of reading the CMU capture into a Motion.
  template <class What>
  Status ReadNumberOf(const What& what, double* out) {
    if (AtEnd())
      return Fail(Line(), "expected " + what() + " (a number), found the end of the file");
    const Token& t = Peek();
    auto bad = [&] {
      return Fail(t.line, "expected " + what() + " (a finite decimal number), found '" +
                              std::string(t.text) + "'");
    };
    auto numeric = [](char c) {
      return (c >= '0' && c <= '9') || c == '+' || c == '-' || c == '.' || c == 'e' || c == 'E';
    };
    std::string_view s = t.text;
    if (s.empty() || !std::all_of(s.begin(), s.end(), numeric)) return bad();
    if (s.front() == '+') s.remove_prefix(1);  // from_chars takes no leading '+'
    if (s.empty() || s.front() == '+') return bad();
    double v = 0.0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (r.ec == std::errc::result_out_of_range) {
      return Fail(t.line, "expected " + what() + " (a finite decimal number), found '" +
                              std::string(t.text) + "', which is out of the range of a double");
    }
    if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v)) return bad();
    ++pos_;
    *out = v;
    return Status::Ok();
  }

  // ROOT/JOINT name { OFFSET x y z CHANNELS n ... (JOINT ... | End Site { OFFSET x y z })* }
  Status ReadJoint(int parent) {
    const Token keyword = Next();  // ROOT or JOINT
    // the name is the rest of the keyword's line (some exporters put spaces in names)
    std::string name;
    while (!AtEnd() && Peek().line == keyword.line && Peek().text != "{") {
      name += (name.empty() ? "" : " ") + std::string(Next().text);
    }
    if (name.empty()) {
      return Fail(Line(), "expected a joint name after " + std::string(keyword.text) + ", found " +
                              Found());
    }
    const int index = static_cast<int>(file_.joints.size());
    BvhJoint joint;
    joint.name = name;
    joint.parent = parent;
    file_.joints.push_back(joint);
    const std::string who = "joint '" + name + "'";
    if (AtEnd() || Peek().text != "{") {
      return Fail(Line(), "expected '{' after " + std::string(keyword.text) + " " + name +
                              ", found " + Found());
    }
    const int open_line = Next().line;
    if (Status s = ExpectKeyword("OFFSET", "as the first entry of " + who); !s.ok()) return s;
    Eigen::Vector3d offset;
    for (int k = 0; k < 3; ++k) {
      if (Status s = ReadNumber("OFFSET " + std::string(1, "xyz"[k]) + " of " + who, &offset[k]);
          !s.ok()) {
        return s;
      }
    }
    file_.joints[static_cast<size_t>(index)].offset = offset;
    if (Status s = ExpectKeyword("CHANNELS", "after the OFFSET of " + who); !s.ok()) return s;
    if (Status s = ReadChannels(index); !s.ok()) return s;
    while (true) {
      if (AtEnd()) {
        return Fail(last_line_, "the file ends inside " + who +
                                    "; expected '}' to close the '{' on line " +
                                    std::to_string(open_line));
      }
      const Token& t = Peek();
      if (t.text == "}") {
        ++pos_;
        break;
      }
      if (t.text == "JOINT") {
        if (Status s = ReadJoint(index); !s.ok()) return s;
      } else if (t.text == "End") {
        if (Status s = ReadEndSite(index); !s.ok()) return s;
      } else if (t.text == "MOTION" || t.text == "ROOT") {
        return Fail(t.line, "found " + std::string(t.text) + " inside " + who +
                                "; expected '}' to close the '{' on line " +
                                std::to_string(open_line) + " (the braces are unbalanced)");
      } else {
        return Fail(t.line, "expected JOINT, End Site or '}' in " + who + ", found '" +
                                std::string(t.text) + "'");
      }
    }
    // a joint without children or End Site is accepted: some exporters write them
    return Status::Ok();
  }

  Status ReadChannels(int index) {
    BvhJoint& joint = file_.joints[static_cast<size_t>(index)];
    const std::string who = "joint '" + joint.name + "'";
    const int line = tokens_[pos_ - 1].line;
    if (AtEnd())
      return Fail(Line(), "expected the channel count of " + who + ", found the end of the file");
    const Token count_token = Peek();
    int count = -1;
    {
      const std::string_view s = count_token.text;
      const auto r = std::from_chars(s.data(), s.data() + s.size(), count);
      if (r.ec != std::errc() || r.ptr != s.data() + s.size() || count < 0 || count > 6) {
        return Fail(count_token.line, "expected the channel count of " + who +
                                          " (0 to 6), found '" + std::string(s) + "'");
      }
    }
    ++pos_;
    // The names are the tokens on the CHANNELS line up to the next keyword, and any channel names
    // on the lines after it (a list wrapped by hand); so a wrong count is reported as such rather
    // than as an odd token.
    std::vector<BvhChannel> channels;
    while (!AtEnd()) {
      const Token& t = Peek();
      BvhChannel c = BvhChannel::kXposition;
      const bool known = ParseChannelName(t.text, &c);
      if (t.line != line && !known) break;
      if (t.text == "{" || t.text == "}" || t.text == "JOINT" || t.text == "End" ||
          t.text == "ROOT" || t.text == "MOTION") {
        break;
      }
      if (!known) {
        return Fail(t.line,
                    "unknown channel '" + std::string(t.text) + "' in " + who +
                        "; allowed: Xposition Yposition Zposition Xrotation Yrotation Zrotation");
      }
      if (std::find(channels.begin(), channels.end(), c) != channels.end()) {
        return Fail(t.line,
                    "channel " + std::string(ChannelName(c)) + " is listed twice in " + who);
      }
      channels.push_back(c);
      ++pos_;
    }
    if (static_cast<int>(channels.size()) != count) {
      return Fail(line, "CHANNELS of " + who + " declares " + std::to_string(count) +
                            " channels but lists " + std::to_string(channels.size()) + " (" +
                            ChannelList(channels) + ")");
    }
    joint.channels = std::move(channels);
    return Status::Ok();
  }

  Status ReadEndSite(int parent) {
    ++pos_;  // "End"
    const std::string parent_name = file_.joints[static_cast<size_t>(parent)].name;
    if (AtEnd() || Peek().text != "Site") {
      return Fail(Line(),
                  "expected 'Site' after 'End' in joint '" + parent_name + "', found " + Found());
    }
    ++pos_;
    const std::string who = "the End Site of joint '" + parent_name + "'";
    if (AtEnd() || Peek().text != "{")
      return Fail(Line(), "expected '{' after End Site, found " + Found());
    const int open_line = Next().line;
    if (Status s = ExpectKeyword("OFFSET", "in " + who); !s.ok()) return s;
    BvhJoint site;
    site.name = parent_name + "_end";
    site.parent = parent;
    site.end_site = true;
    for (int k = 0; k < 3; ++k) {
      if (Status s =
              ReadNumber("OFFSET " + std::string(1, "xyz"[k]) + " of " + who, &site.offset[k]);
          !s.ok()) {
        return s;
      }
    }
    if (AtEnd() || Peek().text != "}") {
      return Fail(Line(), "expected '}' to close " + who + " (opened on line " +
                              std::to_string(open_line) + "), found " + Found());
    }
    ++pos_;
    file_.joints.push_back(site);
    return Status::Ok();
  }

  Result<BvhFile> ReadMotion() {
    const size_t channels = file_.channel_count();
    // Frames: N (also "Frames:N" and "Frames : N")
    if (AtEnd()) return Fail(Line(), "expected 'Frames:' after MOTION, found the end of the file");
    const int frames_line = Peek().line;
    std::string_view frames_text;
    if (Peek().text == "Frames:") {
      ++pos_;
    } else if (Peek().text == "Frames" && pos_ + 1 < tokens_.size() &&
               tokens_[pos_ + 1].text == ":") {
      pos_ += 2;
    } else if (Peek().text.substr(0, 7) == "Frames:") {
      frames_text = Peek().text.substr(7);
      ++pos_;
    } else {
      return Fail(Line(), "expected 'Frames:' after MOTION, found " + Found());
    }
    if (frames_text.empty()) {
      if (AtEnd())
        return Fail(Line(), "expected the frame count after 'Frames:', found the end of the file");
      frames_text = Next().text;
    }
    long long frames = -1;
    {
      const auto r =
          std::from_chars(frames_text.data(), frames_text.data() + frames_text.size(), frames);
      if (r.ec != std::errc() || r.ptr != frames_text.data() + frames_text.size() || frames < 0) {
        return Fail(frames_line,
                    "expected the frame count after 'Frames:' (a whole number ≥ 0), found '" +
                        std::string(frames_text) + "'");
      }
    }
    // Frame Time: t
    if (AtEnd() || Peek().text != "Frame") {
      return Fail(Line(), "expected 'Frame Time:' after the frame count, found " + Found());
    }
    ++pos_;
    if (AtEnd() || Peek().text != "Time:") {
      return Fail(Line(),
                  "expected 'Frame Time:' after the frame count, found 'Frame' then " + Found());
    }
    ++pos_;
    const int time_line = Line();
    if (Status s = ReadNumber("the frame time in seconds", &file_.frame_time); !s.ok()) return s;
    if (!(file_.frame_time > 0.0)) {
      return Fail(time_line, "Frame Time " + FormatShortest(file_.frame_time) +
                                 " s is not allowed; it must be > 0");
    }
    // One frame per line, each with exactly the hierarchy's channel count. A hierarchy without
    // channels has empty frame lines, which are not told apart from blank ones.
    file_.values.clear();
    if (channels == 0) frames = 0;
    file_.values.reserve(static_cast<size_t>(frames) * channels);
    for (long long f = 0; f < frames; ++f) {
      if (AtEnd()) {
        return Fail(last_line_, "the file ends after " + std::to_string(f) +
                                    " frames; 'Frames:' on line " + std::to_string(frames_line) +
                                    " declares " + std::to_string(frames));
      }
      const int line = Peek().line;
      size_t n = 0;
      while (pos_ + n < tokens_.size() && tokens_[pos_ + n].line == line) ++n;
      if (n != channels) {
        return Fail(line, "frame " + std::to_string(f + 1) + " has " + std::to_string(n) +
                              " values, the hierarchy declares " + std::to_string(channels) +
                              " channels");
      }
      for (size_t k = 0; k < n; ++k) {
        double v = 0.0;
        if (Status s = ReadNumberOf(
                [&] {
                  return "value " + std::to_string(k + 1) + " of frame " + std::to_string(f + 1);
                },
                &v);
            !s.ok()) {
          return s;
        }
        file_.values.push_back(v);
      }
    }
    if (!AtEnd()) {
      return Fail(Line(), "'Frames:' on line " + std::to_string(frames_line) + " declares " +
                              std::to_string(frames) +
                              " frames, but more values follow: " + Found());
    }
    return file_;
  }

  std::string_view source_;
  std::vector<Token> tokens_;
  size_t pos_ = 0;
  int last_line_ = 1;
  BvhFile file_;
};

// ---------------------------------------------------------------------------------------------
// Writing

void WriteJoint(const BvhFile& file, const std::vector<std::vector<int>>& children,
                const std::vector<size_t>& column, int j, int depth, std::string& out,
                std::vector<size_t>& order) {
  const BvhJoint& joint = file.joints[static_cast<size_t>(j)];
  const std::string indent(static_cast<size_t>(depth), '\t');
  const std::string inner(static_cast<size_t>(depth + 1), '\t');
  if (joint.end_site) {
    out += indent + "End Site\n";
  } else {
    out += indent + (joint.parent < 0 ? "ROOT " : "JOINT ") + joint.name + "\n";
  }
  out += indent + "{\n";
  out += inner + "OFFSET " + FormatShortest(joint.offset.x()) + " " +
         FormatShortest(joint.offset.y()) + " " + FormatShortest(joint.offset.z()) + "\n";
  if (!joint.end_site) {
    out += inner + "CHANNELS " + std::to_string(joint.channels.size());
    for (BvhChannel c : joint.channels) out += std::string(" ") + ChannelName(c);
    out += "\n";
    for (size_t k = 0; k < joint.channels.size(); ++k)
      order.push_back(column[static_cast<size_t>(j)] + k);
  }
  for (int c : children[static_cast<size_t>(j)])
    WriteJoint(file, children, column, c, depth + 1, out, order);
  out += indent + "}\n";
}

// ---------------------------------------------------------------------------------------------
// Mass properties

struct MassSum {
  double mass = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  // Σ m c
  struct Part {
    double mass;
    Eigen::Vector3d center;
    Eigen::Matrix3d inertia;  // about its own centre
  };
  std::vector<Part> parts;

  // A capsule from a to b (a sphere when a == b), solid, of density rho.
  void AddCapsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r, double rho) {
    const Eigen::Vector3d d = b - a;
    const double L = d.norm();
    const double mc = rho * kPi * r * r * L;              // the cylinder
    const double mh = rho * 4.0 / 3.0 * kPi * r * r * r;  // both hemispheres
    const double axial = mc * r * r / 2.0 + mh * 2.0 * r * r / 5.0;
    // each hemisphere's own moment about a diameter, moved from its centroid (3r/8 from the flat
    // face) to the capsule centre (L/2 + 3r/8 away)
    const double transverse = mc * (L * L / 12.0 + r * r / 4.0) +
                              mh * (2.0 * r * r / 5.0 + L * L / 4.0 + 3.0 * L * r / 8.0);
    Eigen::Matrix3d I = transverse * Eigen::Matrix3d::Identity();
    if (L > 0.0) {
      const Eigen::Vector3d u = d / L;
      I += (axial - transverse) * u * u.transpose();
    }
    const Eigen::Vector3d c = 0.5 * (a + b);
    parts.push_back({mc + mh, c, I});
    mass += mc + mh;
    moment += (mc + mh) * c;
  }

  void Apply(Body& body) const {
    body.mass = mass;
    body.com = moment / mass;
    body.inertia.setZero();
    for (const Part& p : parts) {
      const Eigen::Vector3d r = p.center - body.com;
      body.inertia +=
          p.inertia + p.mass * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
    }
    body.inertia = 0.5 * (body.inertia + body.inertia.transpose());
  }
};

// The rotation that turns a Y-up file's coordinates into Z-up world ones: Rx(+90°) maps +Y to +Z.
Eigen::Quaterniond YUpRotation() {
  return Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 2.0, Eigen::Vector3d::UnitX()));
}

// The index (0, 1, 2) of a unit coordinate axis, or -1 when `a` is not exactly +x, +y or +z.
int UnitAxisIndex(const Eigen::Vector3d& a) {
  for (int k = 0; k < 3; ++k) {
    if ((a - Eigen::Vector3d::Unit(k)).cwiseAbs().maxCoeff() <= 1e-12) return k;
  }
  return -1;
}

bool IsIdentity(const Eigen::Quaterniond& q, double tol) {
  return (q.toRotationMatrix() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= tol;
}

double WrapNear(double angle, double hint) {
  return angle + 2.0 * kPi * std::round((hint - angle) / (2.0 * kPi));
}

bool EndsWithIgnoreCase(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && EqualsIgnoreCase(s.substr(s.size() - suffix.size()), suffix);
}

}  // namespace

// ---------------------------------------------------------------------------------------------

size_t BvhFile::channel_count() const {
  size_t n = 0;
  for (const BvhJoint& j : joints) n += j.channels.size();
  return n;
}

size_t BvhFile::frame_count() const {
  const size_t n = channel_count();
  return n == 0 ? 0 : values.size() / n;
}

Result<BvhFile> ParseBvh(std::string_view text, std::string_view source_name) {
  return BvhParser(text, source_name).Parse();
}

Result<BvhFile> ReadBvh(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return Status::Error("cannot open BVH file '" + path + "': " + std::strerror(errno));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad())
    return Status::Error("cannot read BVH file '" + path + "': " + std::strerror(errno));
  return ParseBvh(text.str(), path);
}

std::string WriteBvhText(const BvhFile& file) {
  // Children in file order; the columns of each joint's channels in `values`, in `joints` order.
  // The hierarchy is written depth first, so the value columns are written in that order (the same
  // as `joints` order for a file that was read, whatever order a hand-built one lists them in).
  const size_t nj = file.joints.size();
  std::vector<std::vector<int>> children(nj);
  std::vector<size_t> column(nj, 0);
  std::vector<int> roots;
  size_t channels = 0;
  for (size_t j = 0; j < nj; ++j) {
    const int p = file.joints[j].parent;
    CHOREO_ASSERT(p < static_cast<int>(j), "BvhFile joints must list parents before children");
    if (p < 0) {
      roots.push_back(static_cast<int>(j));
    } else {
      children[static_cast<size_t>(p)].push_back(static_cast<int>(j));
    }
    column[j] = channels;
    channels += file.joints[j].channels.size();
  }
  std::string out = "HIERARCHY\n";
  std::vector<size_t> order;
  for (int r : roots) WriteJoint(file, children, column, r, 0, out, order);
  const size_t frames = file.frame_count();
  out += "MOTION\n";
  out += "Frames: " + std::to_string(frames) + "\n";
  out += "Frame Time: " + FormatShortest(file.frame_time) + "\n";
  for (size_t f = 0; f < frames; ++f) {
    const double* row = file.values.data() + f * channels;
    for (size_t k = 0; k < order.size(); ++k) {
      if (k > 0) out += ' ';
      out += FormatShortest(row[order[k]]);
    }
    out += '\n';
  }
  return out;
}

Status WriteBvh(const BvhFile& file, const std::string& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return Status::Error("cannot create BVH file '" + path + "': " + std::strerror(errno));
  out << WriteBvhText(file);
  out.close();
  if (!out) return Status::Error("cannot write BVH file '" + path + "': " + std::strerror(errno));
  return Status::Ok();
}

// ---------------------------------------------------------------------------------------------

// Bodies: one per ROOT/JOINT (End Sites only lengthen their parent's bones), named after it, in
// file order, with its frame at the BVH joint. Mass: a solid capsule from the body origin to each
// child joint and End Site (radius max(0.02 m, radius_ratio × length), `density`); bones of zero
// length are skipped unless they are all the body has, and a body with no bone of any length gets
// a sphere of radius 0.02 m, so every body has positive mass and a physical inertia. The capsules
// are also the body's shapes. Contact points: at every End Site tip (the bone's radius) and at the
// origin of every body that has an End Site (the last joint of a chain: the toe base, the wrist),
// because BVH skeletons have no heel or palm to stand on.
Result<Motion> BvhToCharacter(const BvhFile& file, const BvhImportOptions& options) {
  if (!(options.scale > 0.0) || !std::isfinite(options.scale)) {
    return Status::Error("BVH import: scale " + Num(options.scale) +
                         " is not allowed; it must be > 0 (file units to metres)");
  }
  if (!(options.density > 0.0) || !std::isfinite(options.density)) {
    return Status::Error("BVH import: density " + Num(options.density) +
                         " kg/m³ is not allowed; it must be > 0");
  }
  if (!(options.radius_ratio >= 0.0) || !std::isfinite(options.radius_ratio)) {
    return Status::Error("BVH import: radius_ratio " + Num(options.radius_ratio) +
                         " is not allowed; it must be ≥ 0");
  }
  const size_t nj = file.joints.size();
  const size_t channel_count = file.channel_count();
  if (nj == 0) return Status::Error("BVH import: the file has no joints");
  if (channel_count > 0 && file.values.size() % channel_count != 0) {
    return Status::Error("BVH import: " + std::to_string(file.values.size()) +
                         " values are not a whole number of " + std::to_string(channel_count) +
                         "-channel frames");
  }
  if (!(file.frame_time > 0.0)) {
    return Status::Error("BVH import: frame time " + Num(file.frame_time) +
                         " s is not allowed; it must be > 0");
  }

  CharacterModel model;
  model.name = "bvh";
  std::vector<int> body_of(nj, -1);
  // per body: the value column of each joint coordinate, and which coordinates are angles
  std::vector<std::vector<size_t>> q_columns;
  std::vector<std::vector<bool>> is_angle;
  size_t column = 0;
  for (size_t j = 0; j < nj; ++j) {
    const BvhJoint& bj = file.joints[j];
    const std::string who = "BVH joint '" + bj.name + "'";
    if (bj.parent >= static_cast<int>(j) || bj.parent < -1) {
      return Status::Error(who + ": parent " + std::to_string(bj.parent) +
                           " does not come before it");
    }
    if (bj.end_site) {
      if (bj.parent < 0 || file.joints[static_cast<size_t>(bj.parent)].end_site) {
        return Status::Error(who + ": an End Site must belong to a ROOT or JOINT");
      }
      if (!bj.channels.empty()) return Status::Error(who + ": an End Site has no channels");
      continue;
    }
    if (!bj.offset.allFinite()) return Status::Error(who + ": OFFSET is not finite");
    Body body;
    body.name = bj.name;
    body.parent = bj.parent < 0 ? -1 : body_of[static_cast<size_t>(bj.parent)];
    if (bj.parent >= 0 && body.parent < 0)
      return Status::Error(who + ": its parent is an End Site");
    Joint& joint = body.joint;
    joint.name = bj.name;
    int positions = 0, rotations = 0;
    for (BvhChannel c : bj.channels) (IsRotation(c) ? rotations : positions)++;
    std::vector<size_t> cols;
    std::vector<bool> angles;
    if (positions == 0 && rotations == 0) {
      joint.type = JointType::kFixed;
    } else if (positions == 0 && rotations == 1) {
      joint.type = JointType::kRevolute;
      joint.axis = Eigen::Vector3d::Unit(ChannelAxis(bj.channels[0]));
      cols.push_back(column);
      angles.push_back(true);
    } else if (rotations == 3 && (positions == 0 || (positions == 3 && bj.parent < 0)) &&
               [&] {  // each axis once (ParseBvh already refuses repeats; a hand-built file may
                      // not)
                 int seen = 0;
                 for (BvhChannel c : bj.channels) seen |= 1 << static_cast<int>(c);
                 return (seen & 0x38) == 0x38 && (positions == 0 || (seen & 0x7) == 0x7);
               }()) {
      joint.type = positions == 3 ? JointType::kFreeEuler : JointType::kEuler3;
      if (positions == 3) {
        // translation coordinates always x, y, z, whatever order the file lists them in
        for (int axis = 0; axis < 3; ++axis) {
          for (size_t k = 0; k < bj.channels.size(); ++k) {
            if (!IsRotation(bj.channels[k]) && ChannelAxis(bj.channels[k]) == axis)
              cols.push_back(column + k);
          }
          angles.push_back(false);
        }
      }
      size_t r = 0;
      for (size_t k = 0; k < bj.channels.size(); ++k) {
        if (!IsRotation(bj.channels[k])) continue;
        joint.axes[r++] = Eigen::Vector3d::Unit(ChannelAxis(bj.channels[k]));
        cols.push_back(column + k);
        angles.push_back(true);
      }
    } else {
      return Status::Error(who + ": channels " + ChannelList(bj.channels) +
                           " cannot become a joint; allowed: none (fixed), one rotation "
                           "(revolute), three rotations (euler3), "
                           "or three positions and three rotations on a ROOT (free_euler)");
    }
    column += bj.channels.size();
    body.offset = bj.offset * options.scale;
    if (bj.parent < 0 && options.y_up) {
      // The root's frame is turned, and its OFFSET with it, so that every coordinate below stays
      // the file's own number (scaled) while the world is Z-up.
      body.orientation = YUpRotation();
      body.offset = body.orientation * body.offset;
    }
    body_of[j] = static_cast<int>(model.bodies.size());
    model.bodies.push_back(std::move(body));
    q_columns.push_back(std::move(cols));
    is_angle.push_back(std::move(angles));
  }

  // bones, mass, shapes and contact points
  for (size_t j = 0; j < nj; ++j) {
    if (file.joints[j].end_site) continue;
    const int b = body_of[j];
    Body& body = model.bodies[static_cast<size_t>(b)];
    std::vector<Eigen::Vector3d> bones;
    std::vector<Eigen::Vector3d> tips;  // End Site tips
    for (size_t c = j + 1; c < nj; ++c) {
      if (file.joints[c].parent != static_cast<int>(j)) continue;
      const Eigen::Vector3d tip = file.joints[c].offset * options.scale;
      bones.push_back(tip);
      if (file.joints[c].end_site) tips.push_back(tip);
    }
    MassSum sum;
    bool any_length = false;
    for (const Eigen::Vector3d& v : bones) any_length = any_length || v.norm() > 0.0;
    for (const Eigen::Vector3d& v : bones) {
      if (any_length && v.norm() == 0.0) continue;
      const double r = std::max(kMinRadius, options.radius_ratio * v.norm());
      sum.AddCapsule(Eigen::Vector3d::Zero(), v, r, options.density);
      BodyShape shape;
      shape.kind = v.norm() > 0.0 ? BodyShape::Kind::kCapsule : BodyShape::Kind::kSphere;
      shape.from = Eigen::Vector3d::Zero();
      shape.to = v;
      shape.radius = r;
      body.shapes.push_back(shape);
    }
    if (sum.parts.empty()) {
      sum.AddCapsule(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), kMinRadius, options.density);
      BodyShape shape;
      shape.kind = BodyShape::Kind::kSphere;
      shape.radius = kMinRadius;
      body.shapes.push_back(shape);
    }
    sum.Apply(body);
    bool origin_contact = false;
    for (const Eigen::Vector3d& tip : tips) {
      const double r = std::max(kMinRadius, options.radius_ratio * tip.norm());
      model.contacts.push_back({b, tip, r});
      if (!origin_contact && tip.norm() > 0.0)
        model.contacts.push_back({b, Eigen::Vector3d::Zero(), r});
      origin_contact = true;
    }
  }

  if (Status s = model.Validate(); !s.ok()) return s;

  // motion: degrees → radians, file units → metres
  const size_t frames = file.frame_count();
  std::vector<double> coordinates(frames * static_cast<size_t>(model.nq));
  for (size_t f = 0; f < frames; ++f) {
    const double* row = file.values.data() + f * channel_count;
    double* q = coordinates.data() + f * static_cast<size_t>(model.nq);
    for (size_t b = 0; b < model.bodies.size(); ++b) {
      const int q0 = model.q_index[b];
      for (size_t k = 0; k < q_columns[b].size(); ++k) {
        const double v = row[q_columns[b][k]];
        q[q0 + static_cast<int>(k)] = is_angle[b][k] ? v * kDegToRad : v * options.scale;
      }
    }
  }
  Motion out(std::make_shared<const CharacterModel>(std::move(model)), 1.0 / file.frame_time);
  out.q = std::move(coordinates);
  return out;
}

// End Sites: every body without children gets one, at its farthest contact point from the body
// origin (BvhToCharacter puts one at each End Site tip), else at the farthest end of its shapes,
// else at its origin. A body with children gets none.
Result<BvhFile> CharacterToBvh(const Motion& motion, const BvhImportOptions& options) {
  if (!(options.scale > 0.0) || !std::isfinite(options.scale)) {
    return Status::Error("BVH export: scale " + Num(options.scale) +
                         " is not allowed; it must be > 0 (file units to metres)");
  }
  if (!motion.model) return Status::Error("BVH export: the motion has no character model");
  CharacterModel model = *motion.model;
  model.Finalize();
  const std::string who_model = "character '" + model.name + "'";
  const size_t nb = model.bodies.size();
  if (nb == 0) return Status::Error("BVH export: " + who_model + " has no bodies");
  if (model.nq > 0 && motion.q.size() % static_cast<size_t>(model.nq) != 0) {
    return Status::Error("BVH export: the motion of " + who_model + " holds " +
                         std::to_string(motion.q.size()) + " values, not a whole number of " +
                         std::to_string(model.nq) + "-coordinate frames");
  }
  if (!(motion.fps > 0.0) || !std::isfinite(motion.fps)) {
    return Status::Error("BVH export: motion fps " + Num(motion.fps) +
                         " is not allowed; it must be > 0");
  }
  const double inv_scale = 1.0 / options.scale;
  const Eigen::Quaterniond up = options.y_up ? YUpRotation() : Eigen::Quaterniond::Identity();

  BvhFile file;
  file.frame_time = 1.0 / motion.fps;
  std::vector<int> joint_of(nb, -1);
  std::vector<bool> has_child(nb, false);
  for (size_t b = 0; b < nb; ++b) {
    if (model.bodies[b].parent >= 0) has_child[static_cast<size_t>(model.bodies[b].parent)] = true;
  }
  // Per body: how each channel is computed from a frame. A root whose orientation is not the
  // file's up rotation gets its rotation angles re-solved from the composed rotation.
  struct Plan {
    bool fold = false;  // re-solve the Euler angles from (up⁻¹ · orientation · R(q))
    Eigen::Quaterniond pre = Eigen::Quaterniond::Identity();
  };
  std::vector<Plan> plans(nb);
  // The hierarchy: depth first from each root, End Sites after a leaf's channels.
  std::vector<std::vector<int>> children(nb);
  std::vector<int> roots;
  for (size_t b = 0; b < nb; ++b) {
    const int p = model.bodies[b].parent;
    if (p < 0) {
      roots.push_back(static_cast<int>(b));
    } else {
      children[static_cast<size_t>(p)].push_back(static_cast<int>(b));
    }
  }
  std::vector<int> body_order;  // bodies in the order their joints are written
  std::vector<int> stack(roots.rbegin(), roots.rend());
  while (!stack.empty()) {
    const int b = stack.back();
    stack.pop_back();
    body_order.push_back(b);
    for (auto it = children[static_cast<size_t>(b)].rbegin();
         it != children[static_cast<size_t>(b)].rend(); ++it) {
      stack.push_back(*it);
    }
  }
  // joints vector must be parents-first with End Sites right after their body: build depth first
  std::vector<int> file_index(nb, -1);
  for (int b : body_order) {
    const Body& body = model.bodies[static_cast<size_t>(b)];
    const Joint& joint = body.joint;
    const std::string who = "BVH export: body '" + body.name + "', joint '" + joint.name + "' (" +
                            std::string(JointTypeName(joint.type)) + ")";
    BvhJoint bj;
    bj.name = body.name;
    bj.parent = body.parent < 0 ? -1 : file_index[static_cast<size_t>(body.parent)];
    Plan& plan = plans[static_cast<size_t>(b)];
    const bool root = body.parent < 0;
    // The file's frame for this joint: the root's is `up`, every other body's is its parent's.
    const Eigen::Quaterniond frame = root ? up : Eigen::Quaterniond::Identity();
    const bool aligned = IsIdentity(frame.conjugate() * body.orientation, 1e-12);
    bj.offset = (frame.conjugate() * body.offset) * inv_scale;
    switch (joint.type) {
      case JointType::kFixed:
        if (!aligned) {
          return Status::Error(who + ": its orientation is not the identity" +
                               std::string(root && options.y_up ? " (times the Y-up turn)" : "") +
                               ", which a BVH joint without channels cannot express");
        }
        break;
      case JointType::kRevolute: {
        const int k = UnitAxisIndex(joint.axis);
        if (k < 0) {
          return Status::Error(
              who + ": axis " + Vec(joint.axis) +
              " cannot be a BVH channel; allowed: exactly (1, 0, 0), (0, 1, 0) or (0, 0, 1)");
        }
        if (!aligned) {
          return Status::Error(who +
                               ": its orientation is not the identity, which a single BVH rotation "
                               "channel cannot express");
        }
        bj.channels.push_back(static_cast<BvhChannel>(3 + k));
        break;
      }
      case JointType::kEuler3:
      case JointType::kFreeEuler: {
        if (joint.type == JointType::kFreeEuler) {
          if (!root) return Status::Error(who + ": a free_euler joint must connect to the world");
          if (!aligned) {
            // the translation axes turn with the orientation; BVH positions are along the file axes
            return Status::Error(
                who + ": its orientation must be " +
                std::string(options.y_up ? "the Y-up turn Rx(90°)" : "the identity") +
                " for BVH position channels (set options.y_up to match the model)");
          }
          bj.channels = {BvhChannel::kXposition, BvhChannel::kYposition, BvhChannel::kZposition};
        }
        for (size_t k = 0; k < 3; ++k) {
          const int a = UnitAxisIndex(joint.axes[k]);
          if (a < 0) {
            return Status::Error(
                who + ": axes[" + std::to_string(k) + "] " + Vec(joint.axes[k]) +
                " cannot be a BVH channel; allowed: exactly (1, 0, 0), (0, 1, 0) or (0, 0, 1)");
          }
          bj.channels.push_back(static_cast<BvhChannel>(3 + a));
        }
        if (!aligned) {
          plan.fold = true;
          plan.pre = frame.conjugate() * body.orientation;
        }
        break;
      }
      default:
        return Status::Error(
            who + ": BVH has no " + std::string(JointTypeName(joint.type)) +
            " joint; allowed: fixed, revolute, euler3, free_euler (ToEulerJoints converts "
            "ball and free joints)");
    }
    if (bj.channels.size() == 3 && joint.type == JointType::kEuler3) {
      const int a0 = static_cast<int>(bj.channels[0]), a1 = static_cast<int>(bj.channels[1]),
                a2 = static_cast<int>(bj.channels[2]);
      if (a0 == a1 || a1 == a2 || a0 == a2) {
        return Status::Error(who + ": axes " + ChannelList(bj.channels) +
                             " repeat an axis; a BVH joint lists each rotation channel once");
      }
    }
    file_index[static_cast<size_t>(b)] = static_cast<int>(file.joints.size());
    file.joints.push_back(bj);
    if (!has_child[static_cast<size_t>(b)]) {
      // an End Site at the farthest contact point, else shape end, else the origin
      Eigen::Vector3d tip = Eigen::Vector3d::Zero();
      bool found = false;
      for (const ContactPoint& c : model.contacts) {
        if (c.body == b && (!found || c.position.norm() > tip.norm())) {
          tip = c.position;
          found = true;
        }
      }
      if (!found) {
        for (const BodyShape& s : body.shapes) {
          for (const Eigen::Vector3d& p : {s.from, s.to}) {
            if (p.norm() > tip.norm()) tip = p;
          }
        }
      }
      BvhJoint site;
      site.name = body.name + "_end";
      site.parent = file_index[static_cast<size_t>(b)];
      site.end_site = true;
      site.offset = tip * inv_scale;
      file.joints.push_back(site);
    }
  }

  // motion: per frame, the bodies' channels in file order
  const size_t frames = motion.frame_count();
  const size_t channels = file.channel_count();
  file.values.resize(frames * channels);
  std::vector<Eigen::Vector3d> hints(nb, Eigen::Vector3d::Zero());
  for (size_t f = 0; f < frames; ++f) {
    const double* q = motion.frame(f);
    double* row = file.values.data() + f * channels;
    size_t col = 0;
    for (int b : body_order) {
      const Body& body = model.bodies[static_cast<size_t>(b)];
      const double* qb = q + model.q_index[static_cast<size_t>(b)];
      switch (body.joint.type) {
        case JointType::kFixed:
          break;
        case JointType::kRevolute:
          row[col++] = qb[0] * kRadToDeg;
          break;
        case JointType::kEuler3:
        case JointType::kFreeEuler: {
          int k0 = 0;
          if (body.joint.type == JointType::kFreeEuler) {
            for (int k = 0; k < 3; ++k) row[col++] = qb[k] * inv_scale;
            k0 = 3;
          }
          Eigen::Vector3d a(qb[k0], qb[k0 + 1], qb[k0 + 2]);
          const Plan& plan = plans[static_cast<size_t>(b)];
          if (plan.fold) {
            const Eigen::Quaterniond r = plan.pre * EulerToQuaternion(body.joint.axes, a);
            a = f == 0 ? QuaternionToEulerPrincipal(body.joint.axes, r)
                       : QuaternionToEuler(body.joint.axes, r, hints[static_cast<size_t>(b)]);
            hints[static_cast<size_t>(b)] = a;
          }
          for (int k = 0; k < 3; ++k) row[col++] = a[k] * kRadToDeg;
          break;
        }
        default:
          break;
      }
    }
  }
  return file;
}

// ---------------------------------------------------------------------------------------------

Eigen::Quaterniond EulerToQuaternion(const std::array<Eigen::Vector3d, 3>& axes,
                                     const Eigen::Vector3d& angles) {
  Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::AngleAxisd(angles[0], axes[0])) *
                         Eigen::Quaterniond(Eigen::AngleAxisd(angles[1], axes[1])) *
                         Eigen::Quaterniond(Eigen::AngleAxisd(angles[2], axes[2]));
  return q.normalized();
}

namespace {

// Axes a0, a1, a2 that are orthonormal (any permutation of ±x, ±y, ±z, or any other orthonormal
// triple) are turned into x, y, z by M = [a0 a1 a2]: Mᵀ R(aᵢ, θ) M = R(eᵢ, det(M)·θ), so
// R' = Mᵀ R M = Rx(s q0) Ry(s q1) Rz(s q2) with s = det M, solved as an XYZ Tait-Bryan triple.
// Two triples give each rotation: (q0, q1, q2) with |q1| ≤ π/2 and (q0 + π, π − q1, q2 + π).
// With a hint, each angle of both is wrapped by 2π to lie nearest the hint's, and the triple
// nearer the hint (Euclidean distance) is returned; without one, the principal triple (|q1| ≤ π/2,
// |q0|, |q2| ≤ π). At gimbal lock (cos q1 ≈ 0) only q0 ± q2 is defined; q0 is then the hint's (0
// without one). Axes that are not orthonormal (proper Euler orders such as ZXZ included) give NaN.
Eigen::Vector3d SolveEuler(const std::array<Eigen::Vector3d, 3>& axes, const Eigen::Quaterniond& q,
                           const Eigen::Vector3d* hint) {
  Eigen::Matrix3d M;
  M << axes[0], axes[1], axes[2];
  if (!((M.transpose() * M - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-9)) {
    return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  }
  const double s = M.determinant() > 0.0 ? 1.0 : -1.0;
  const Eigen::Matrix3d R = M.transpose() * q.normalized().toRotationMatrix() * M;
  const Eigen::Vector3d h =
      hint ? Eigen::Vector3d(s * *hint) : Eigen::Vector3d::Zero();  // XYZ terms
  // R = Rx(a) Ry(b) Rz(c): R02 = sin b, R12 = −sin a cos b, R22 = cos a cos b,
  // R01 = −cos b sin c, R00 = cos b cos c
  const double cb = std::hypot(R(0, 0), R(0, 1));
  auto wrap = [&](double angle, int k) { return hint ? WrapNear(angle, h[k]) : angle; };
  Eigen::Vector3d best;
  if (cb < 1e-9) {
    const double b = std::atan2(R(0, 2), cb);
    const double a = h[0];
    // Rz(c) = Ry(b)ᵀ Rx(a)ᵀ R
    const Eigen::Matrix3d Rz =
        Eigen::AngleAxisd(b, Eigen::Vector3d::UnitY()).toRotationMatrix().transpose() *
        Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix().transpose() * R;
    const double c = std::atan2(Rz(1, 0), Rz(0, 0));
    best = Eigen::Vector3d(a, wrap(b, 1), wrap(c, 2));
  } else {
    const double a1 = std::atan2(-R(1, 2), R(2, 2));
    const double b1 = std::atan2(R(0, 2), cb);
    const double c1 = std::atan2(-R(0, 1), R(0, 0));
    best = Eigen::Vector3d(a1, b1, c1);
    if (hint) {
      const Eigen::Vector3d first(wrap(a1, 0), wrap(b1, 1), wrap(c1, 2));
      const Eigen::Vector3d second(wrap(a1 + kPi, 0), wrap(kPi - b1, 1), wrap(c1 + kPi, 2));
      best = (first - h).squaredNorm() <= (second - h).squaredNorm() ? first : second;
    }
  }
  return s * best;
}

}  // namespace

Eigen::Vector3d QuaternionToEuler(const std::array<Eigen::Vector3d, 3>& axes,
                                  const Eigen::Quaterniond& q, const Eigen::Vector3d& hint) {
  return SolveEuler(axes, q, &hint);
}

Eigen::Vector3d QuaternionToEulerPrincipal(const std::array<Eigen::Vector3d, 3>& axes,
                                           const Eigen::Quaterniond& q) {
  return SolveEuler(axes, q, nullptr);
}

Motion ToQuaternionJoints(const Motion& motion) {
  CHOREO_ASSERT(motion.model != nullptr, "ToQuaternionJoints: the motion has no model");
  CharacterModel model = *motion.model;
  model.Finalize();
  auto converted = std::make_shared<CharacterModel>(model);
  for (Body& body : converted->bodies) {
    Joint& j = body.joint;
    if (j.type == JointType::kEuler3) {
      j.type = JointType::kBall;
      j.lower.clear();  // a ball joint takes no limits
      j.upper.clear();
    } else if (j.type == JointType::kFreeEuler) {
      // offset and orientation stay as the free joint's neutral pose (NeutralQ reads them)
      j.type = JointType::kFree;
      j.lower.clear();
      j.upper.clear();
    }
  }
  converted->Finalize();
  Motion out(converted, motion.fps);
  out.annotations = motion.annotations;
  out.source = motion.source;
  CHOREO_ASSERT(model.nq == 0 || motion.q.size() % static_cast<size_t>(model.nq) == 0,
                "ToQuaternionJoints: the motion is not a whole number of frames of the model");
  const size_t frames = motion.frame_count();
  const size_t nq = static_cast<size_t>(converted->nq);
  out.q.resize(frames * nq);
  std::vector<Eigen::Quaterniond> previous(model.bodies.size(), Eigen::Quaterniond::Identity());
  for (size_t f = 0; f < frames; ++f) {
    const double* q = motion.frame(f);
    double* r = out.q.data() + f * nq;
    for (size_t b = 0; b < model.bodies.size(); ++b) {
      const Body& body = model.bodies[b];
      const double* qb = q + model.q_index[b];
      double* rb = r + converted->q_index[b];
      // keep each quaternion on the previous frame's hemisphere, so the curve stays continuous
      auto put = [&](Eigen::Quaterniond e, double* dst) {
        if (f > 0 && e.coeffs().dot(previous[b].coeffs()) < 0.0) e.coeffs() = -e.coeffs();
        previous[b] = e;
        dst[0] = e.w();
        dst[1] = e.x();
        dst[2] = e.y();
        dst[3] = e.z();
      };
      switch (body.joint.type) {
        case JointType::kEuler3:
          put(EulerToQuaternion(body.joint.axes, Eigen::Vector3d(qb[0], qb[1], qb[2])), rb);
          break;
        case JointType::kFreeEuler: {
          // free_euler: p = offset + O t, R = O R(euler); free: p = q[0..2], R = quat(q[3..6])
          const Eigen::Vector3d p =
              body.offset + body.orientation * Eigen::Vector3d(qb[0], qb[1], qb[2]);
          rb[0] = p.x();
          rb[1] = p.y();
          rb[2] = p.z();
          put(body.orientation *
                  EulerToQuaternion(body.joint.axes, Eigen::Vector3d(qb[3], qb[4], qb[5])),
              rb + 3);
          break;
        }
        default:
          for (int k = 0; k < JointNq(body.joint.type); ++k) rb[k] = qb[k];
      }
    }
  }
  return out;
}

Motion ToEulerJoints(const Motion& motion, std::shared_ptr<const CharacterModel> euler_model) {
  CHOREO_ASSERT(motion.model != nullptr && euler_model != nullptr,
                "ToEulerJoints: both models are needed");
  CharacterModel qm = *motion.model;
  CharacterModel em = *euler_model;
  qm.Finalize();
  em.Finalize();
  CHOREO_ASSERT(qm.bodies.size() == em.bodies.size(),
                "ToEulerJoints: the two models have different bodies");
  CHOREO_ASSERT(
      qm.nq == 0 || motion.q.size() % static_cast<size_t>(qm.nq) == 0,
      "ToEulerJoints: the motion is not a whole number of frames of the quaternion model");
  Motion out(std::move(euler_model), motion.fps);
  out.annotations = motion.annotations;
  out.source = motion.source;
  const size_t frames = motion.frame_count();
  const size_t nq = static_cast<size_t>(em.nq);
  out.q.resize(frames * nq);
  std::vector<Eigen::Vector3d> hint(em.bodies.size(), Eigen::Vector3d::Zero());
  for (size_t f = 0; f < frames; ++f) {
    const double* q = motion.frame(f);
    double* r = out.q.data() + f * nq;
    for (size_t b = 0; b < em.bodies.size(); ++b) {
      const Body& eb = em.bodies[b];
      const Body& qb_body = qm.bodies[b];
      const double* qb = q + qm.q_index[b];
      double* rb = r + em.q_index[b];
      const JointType et = eb.joint.type, qt = qb_body.joint.type;
      auto quat = [](const double* c) {
        return Eigen::Quaterniond(c[0], c[1], c[2], c[3]).normalized();
      };
      if (et == JointType::kEuler3 && qt == JointType::kBall) {
        // both give R = parent · O · (joint rotation); O may differ between the models
        const Eigen::Quaterniond rel = eb.orientation.conjugate() * qb_body.orientation * quat(qb);
        const Eigen::Vector3d a = f == 0 ? QuaternionToEulerPrincipal(eb.joint.axes, rel)
                                         : QuaternionToEuler(eb.joint.axes, rel, hint[b]);
        hint[b] = a;
        for (int k = 0; k < 3; ++k) rb[k] = a[k];
      } else if (et == JointType::kFreeEuler && qt == JointType::kFree) {
        const Eigen::Vector3d p(qb[0], qb[1], qb[2]);
        const Eigen::Vector3d t = eb.orientation.conjugate() * (p - eb.offset);
        const Eigen::Quaterniond rel = eb.orientation.conjugate() * quat(qb + 3);
        const Eigen::Vector3d a = f == 0 ? QuaternionToEulerPrincipal(eb.joint.axes, rel)
                                         : QuaternionToEuler(eb.joint.axes, rel, hint[b]);
        hint[b] = a;
        for (int k = 0; k < 3; ++k) rb[k] = t[k];
        for (int k = 0; k < 3; ++k) rb[3 + k] = a[k];
      } else {
        CHOREO_ASSERT(
            et == qt,
            "ToEulerJoints: a joint is neither Euler↔quaternion nor the same in both models");
        for (int k = 0; k < JointNq(et); ++k) rb[k] = qb[k];
      }
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------

Result<CharacterModel> LoadCharacter(Host& host, std::string_view model) {
  const std::string value(model);
  const std::vector<std::string> names = BuiltinCharacterNames();
  if (std::find(names.begin(), names.end(), value) != names.end()) return BuiltinCharacter(value);
  auto file_exists = [](const std::string& path) { return std::ifstream(path).good(); };
  if (EndsWithIgnoreCase(value, ".bvh")) {
    Result<BvhFile> file = ReadBvh(value);
    if (!file.ok()) return Status::Error("model '" + value + "': " + file.status().message());
    Result<Motion> character = BvhToCharacter(file.value());
    if (!character.ok())
      return Status::Error("model '" + value + "': " + character.status().message());
    CharacterModel out = *character.value().model;
    // the name is the file's stem: ".../walk.bvh" → "walk"
    out.name = std::filesystem::path(value).stem().string();
    out.source = value;
    if (Status s = out.Validate(); !s.ok()) return s;
    return out;
  }
  if (EndsWithIgnoreCase(value, ".xml") || EndsWithIgnoreCase(value, ".mjcf")) {
    if (!file_exists(value)) {
      return Status::Error("model '" + value + "': cannot open the MJCF file '" + value +
                           "' (it does not exist or cannot be read)");
    }
    CharacterModel out;
    if (Status s = host.ImportCharacter(value, out); !s.ok()) return s;
    return out;
  }
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  return Status::Error("model '" + value + "' is neither a built-in character (" +
                       (list.empty() ? "none" : list) +
                       ") nor a file ending in .bvh, .xml or .mjcf");
}

}  // namespace choreo::sdk
