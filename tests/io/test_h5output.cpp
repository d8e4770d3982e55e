// Tests of io/H5Output (atomic HDF5 result files) and io/H5Input (reading them back).
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <cctype>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/Error.hpp"
#include "core/ParameterSet.hpp"
#include "core/Version.hpp"
#include "io/H5Input.hpp"
#include "io/H5Output.hpp"

namespace fs = std::filesystem;
using granlc::InputError;
using granlc::io::H5Input;
using granlc::io::H5Output;

namespace {

class H5OutputTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("granlc-test-h5-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string file(const std::string& name) const { return (dir_ / name).string(); }

  // Names of every entry in the test directory.
  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename());
    return names;
  }

  fs::path dir_;
};

template <class F>
std::string inputErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError thrown";
  return {};
}

}  // namespace

TEST_F(H5OutputTest, DatasetsRoundTrip) {
  const std::string path = file("out.h5");
  const std::vector<double> d{1.5, -2.25, 3e-300, 1e300};
  const std::vector<float> f{0.5f, 1.25f};
  const std::vector<std::int64_t> i{-3, 0, std::int64_t{1} << 40};
  const std::vector<double> grid{1, 2, 3, 4, 5, 6};
  {
    H5Output out(path);
    EXPECT_EQ(out.path(), path);
    out.write("d", d);
    out.write("/group/f", f);
    out.write("group/sub/deeper/i", i);
    out.write("grid", grid, {2, 3});
    out.write("scalars/x", 0.125);
    out.write("scalars/n", std::int64_t{-42});
    out.writeString("text/ascii", "hello");
    out.writeString("text/utf8", "θ ∈ [0, π/2], Π");
    out.writeString("text/empty", "");
    out.write("empty", std::vector<double>{});
    out.commit();
  }
  ASSERT_TRUE(fs::exists(path));
  H5Input in(path);
  EXPECT_EQ(in.path(), path);
  EXPECT_EQ(in.readDoubles("d"), d);
  EXPECT_EQ(in.readDoubles("/d"), d);
  const std::vector<double> fd = in.readDoubles("group/f");
  ASSERT_EQ(fd.size(), f.size());
  for (std::size_t k = 0; k < f.size(); ++k) EXPECT_EQ(fd[k], static_cast<double>(f[k]));
  EXPECT_EQ(in.readInts("group/sub/deeper/i"), i);
  EXPECT_EQ(in.readDoubles("grid"), grid);
  EXPECT_EQ(in.dims("grid"), (std::vector<std::size_t>{2, 3}));
  EXPECT_EQ(in.dims("d"), (std::vector<std::size_t>{d.size()}));
  EXPECT_TRUE(in.dims("scalars/x").empty());
  EXPECT_EQ(in.readDouble("scalars/x"), 0.125);
  EXPECT_EQ(in.readInt("scalars/n"), -42);
  EXPECT_EQ(in.readDouble("scalars/n"), -42.0) << "integers convert to double";
  EXPECT_EQ(in.readString("text/ascii"), "hello");
  EXPECT_EQ(in.readString("text/utf8"), "θ ∈ [0, π/2], Π");
  EXPECT_EQ(in.readString("text/empty"), "");
  EXPECT_TRUE(in.readDoubles("empty").empty());
  EXPECT_EQ(in.dims("empty"), (std::vector<std::size_t>{0}));

  EXPECT_TRUE(in.exists("/"));
  EXPECT_TRUE(in.isGroup("group/sub"));
  EXPECT_TRUE(in.isDataset("group/sub/deeper/i"));
  EXPECT_FALSE(in.isDataset("group/sub"));
  EXPECT_FALSE(in.exists("group/nothing/here"));
  // Creation order, not alphabetical.
  EXPECT_EQ(in.children("/"), (std::vector<std::string>{"d", "group", "grid", "scalars", "text",
                                                         "empty"}));
  EXPECT_EQ(in.children("text"), (std::vector<std::string>{"ascii", "utf8", "empty"}));
}

TEST_F(H5OutputTest, Attributes) {
  const std::string path = file("attrs.h5");
  {
    H5Output out(path);
    out.write("data/x", std::vector<double>{1, 2, 3});
    out.attribute("/", "title", std::string("root attribute"));
    out.attribute("data", "alpha", 5.0);
    out.attribute("data/x", "units", std::string("deg"));
    out.attribute("data/x", "count", std::int64_t{3});
    out.attribute("new/group", "list", std::vector<double>{0.5, 1.5});
    out.attribute("new/group", "nothing", std::vector<double>{});
    out.attribute("data", "alpha", 7.0);  // replaces
    out.commit();
  }
  H5Input in(path);
  EXPECT_EQ(in.attributeString("/", "title"), "root attribute");
  EXPECT_EQ(in.attributeDouble("data", "alpha"), 7.0);
  EXPECT_EQ(in.attributeString("data/x", "units"), "deg");
  EXPECT_EQ(in.attributeInt("data/x", "count"), 3);
  EXPECT_EQ(in.attributeDouble("data/x", "count"), 3.0);
  EXPECT_TRUE(in.isGroup("new/group"));
  EXPECT_EQ(in.attributeDoubles("new/group", "list"), (std::vector<double>{0.5, 1.5}));
  EXPECT_TRUE(in.attributeDoubles("new/group", "nothing").empty());
  EXPECT_TRUE(in.hasAttribute("data", "alpha"));
  EXPECT_FALSE(in.hasAttribute("data", "beta"));
  EXPECT_FALSE(in.hasAttribute("no/such/object", "alpha"));
  EXPECT_EQ(in.attributeNames("data/x"), (std::vector<std::string>{"units", "count"}));
}

TEST_F(H5OutputTest, TemporaryFileUntilCommit) {
  const std::string path = file("atomic.h5");
  H5Output out(path);
  out.write("x", 1.0);
  EXPECT_FALSE(fs::exists(path)) << "nothing at the final path before commit()";
  const std::vector<std::string> before = listing();
  ASSERT_EQ(before.size(), 1u);
  EXPECT_EQ(before[0], "atomic.h5.tmp." + std::to_string(::getpid()));
  out.commit();
  EXPECT_EQ(listing(), (std::vector<std::string>{"atomic.h5"}));
  EXPECT_THROW(out.write("y", 2.0), std::logic_error);
  EXPECT_THROW(out.attribute("/", "k", 1.0), std::logic_error);
  EXPECT_THROW(out.commit(), std::logic_error);
}

TEST_F(H5OutputTest, DestructorRemovesUncommittedFile) {
  const std::string path = file("abandoned.h5");
  {
    H5Output out(path);
    out.write("x", std::vector<double>(1000, 1.0));
  }
  EXPECT_TRUE(listing().empty());
  try {
    H5Output out(path);
    out.write("x", 1.0);
    throw std::runtime_error("run failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_TRUE(listing().empty());
}

TEST_F(H5OutputTest, ExistingFileReplacedOnlyByCommit) {
  const std::string path = file("result.h5");
  {
    H5Output out(path);
    out.write("version", std::int64_t{1});
    out.commit();
  }
  {
    H5Output out(path);
    out.write("version", std::int64_t{2});
    // not committed: the old result stays
  }
  EXPECT_EQ(H5Input(path).readInt("version"), 1);
  {
    H5Output out(path);
    out.write("version", std::int64_t{3});
    out.commit();
  }
  EXPECT_EQ(H5Input(path).readInt("version"), 3);
  EXPECT_EQ(listing().size(), 1u);
}

TEST_F(H5OutputTest, InvalidWrites) {
  H5Output out(file("bad.h5"));
  out.write("a/b", 1.0);
  EXPECT_THROW(out.write("a/b", 2.0), std::runtime_error) << "dataset exists";
  EXPECT_THROW(out.write("a/b/c", 2.0), std::runtime_error) << "parent is a dataset";
  EXPECT_THROW(out.write("m", std::vector<double>{1, 2, 3}, {2, 2}), std::invalid_argument);
  EXPECT_THROW(out.write("", 1.0), std::invalid_argument);
  EXPECT_THROW(out.write("x//y", 1.0), std::invalid_argument);
  EXPECT_THROW(out.write("x/", 1.0), std::invalid_argument);
  EXPECT_THROW(out.attribute("a", "", 1.0), std::invalid_argument);
  // The file is still usable after the failures.
  out.write("ok", 3.0);
  out.commit();
  EXPECT_EQ(H5Input(file("bad.h5")).readDouble("ok"), 3.0);
}

TEST_F(H5OutputTest, UncreatableFileIsAnInputError) {
  const std::string missingDir = file("no/such/dir/out.h5");
  const std::string msg = inputErrorOf([&] { H5Output out(missingDir); });
  EXPECT_NE(msg.find(missingDir), std::string::npos) << msg;
  const std::string isDir = inputErrorOf([&] { H5Output out(dir_.string()); });
  EXPECT_NE(isDir.find(dir_.string()), std::string::npos) << isDir;
  EXPECT_THROW(H5Output out(""), InputError);
  if (::geteuid() != 0) {  // root can write anywhere
    fs::create_directories(dir_ / "ro");
    fs::permissions(dir_ / "ro", fs::perms::owner_read | fs::perms::owner_exec);
    EXPECT_THROW(H5Output out(file("ro/out.h5")), InputError);
    fs::permissions(dir_ / "ro", fs::perms::owner_all);
  }
}

TEST_F(H5OutputTest, WriteConfig) {
  double phi = 0.6;
  int L = 32;
  bool flag = true;
  bool off = false;
  std::string method = "kinsol";
  std::vector<double> alphas{1.5, 5.0};
  std::vector<double> none;
  granlc::ParameterSet ps("solve");
  ps.add("phi", phi, "1", "volume fraction", granlc::Range::open(0, 1));
  ps.add("L", L, "1", "truncation", granlc::Range::atLeast(2)).even_only = true;
  ps.add("flag", flag, "a switch");
  ps.add("off", off, "another switch");
  ps.add("method", method, "method", {"cvode", "kinsol"});
  ps.add("alphas", alphas, "1", "aspect ratios");
  ps.add("none", none, "1", "empty list");

  const std::string path = file("config.h5");
  {
    H5Output out(path);
    out.writeConfig(ps);
    out.commit();
  }
  H5Input in(path);
  EXPECT_EQ(in.attributeDouble("/config", "phi"), phi);
  EXPECT_EQ(in.attributeInt("/config", "L"), L);
  EXPECT_EQ(in.attributeInt("/config", "flag"), 1);
  EXPECT_EQ(in.attributeInt("/config", "off"), 0);
  EXPECT_THROW(in.attributeInt("/config", "phi"), InputError) << "phi is stored as a float";
  EXPECT_EQ(in.attributeString("/config", "method"), method);
  EXPECT_EQ(in.attributeDoubles("/config", "alphas"), alphas);
  EXPECT_TRUE(in.attributeDoubles("/config", "none").empty());
  EXPECT_EQ(in.attributeString("/config", "command"), "solve");
  EXPECT_EQ(in.attributeString("/config", "granlc_version"), granlc::kVersion);
  EXPECT_EQ(in.attributeString("/config", "config_toml"), ps.toToml());
  const std::string created = in.attributeString("/config", "created_utc");
  // YYYY-MM-DDTHH:MM:SSZ (checked by hand: std::regex trips GCC 12 warnings under ASan)
  const std::string shape = "dddd-dd-ddTdd:dd:ddZ";
  ASSERT_EQ(created.size(), shape.size()) << created;
  for (std::size_t k = 0; k < shape.size(); ++k) {
    if (shape[k] == 'd') {
      EXPECT_TRUE(std::isdigit(static_cast<unsigned char>(created[k]))) << created;
    } else {
      EXPECT_EQ(created[k], shape[k]) << created;
    }
  }
  // One attribute per parameter plus the four fixed ones, parameters first in order.
  const std::vector<std::string> names = in.attributeNames("/config");
  ASSERT_EQ(names.size(), ps.all().size() + 4);
  for (std::size_t k = 0; k < ps.all().size(); ++k) EXPECT_EQ(names[k], ps.all()[k].key);
}

TEST_F(H5OutputTest, InputErrorsNameFileAndObject) {
  const std::string path = file("read.h5");
  {
    H5Output out(path);
    out.write("summary/S2", std::vector<double>{0.9, 0.8});
    out.writeString("summary/branch", "nematic");
    out.commit();
  }
  H5Input in(path);
  std::string msg = inputErrorOf([&] { in.readDoubles("summary/S4"); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("summary/S4"), std::string::npos) << msg;
  msg = inputErrorOf([&] { in.readDoubles("missing/group/S4"); });
  EXPECT_NE(msg.find("missing/group/S4"), std::string::npos) << msg;
  msg = inputErrorOf([&] { in.readDoubles("summary"); });
  EXPECT_NE(msg.find("not a dataset"), std::string::npos) << msg;
  msg = inputErrorOf([&] { in.readDouble("summary/S2"); });
  EXPECT_NE(msg.find("summary/S2"), std::string::npos) << msg;
  msg = inputErrorOf([&] { in.readDoubles("summary/branch"); });
  EXPECT_NE(msg.find("not numeric"), std::string::npos) << msg;
  msg = inputErrorOf([&] { in.readString("summary/S2"); });
  EXPECT_NE(msg.find("not a string"), std::string::npos) << msg;
  msg = inputErrorOf([&] { in.attributeDouble("/config", "phi"); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  msg = inputErrorOf([&] { in.attributeDouble("summary", "phi"); });
  EXPECT_NE(msg.find("phi"), std::string::npos) << msg;
  EXPECT_NE(msg.find("summary"), std::string::npos) << msg;
  EXPECT_THROW(in.children("summary/S2"), InputError);

  const std::string missing = file("nothing.h5");
  msg = inputErrorOf([&] { H5Input bad(missing); });
  EXPECT_NE(msg.find(missing), std::string::npos) << msg;
  const std::string text = file("text.h5");
  std::ofstream(text) << "not an HDF5 file\n";
  msg = inputErrorOf([&] { H5Input bad(text); });
  EXPECT_NE(msg.find(text), std::string::npos) << msg;
}

// Files written by other tools may use fixed-length strings; H5Input reads both kinds.
TEST_F(H5OutputTest, ReadsFixedLengthStrings) {
  const std::string path = file("fixed.h5");
  const std::string nullTerm = "null-terminated";
  const std::string spacePad = "space-padded";
  {
    const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t t1 = H5Tcopy(H5T_C_S1);
    H5Tset_size(t1, 32);
    H5Tset_strpad(t1, H5T_STR_NULLTERM);
    std::string buf1 = nullTerm;
    buf1.resize(32, '\0');
    const hid_t a = H5Acreate2(f, "label", t1, space, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(H5Awrite(a, t1, buf1.data()), 0);
    H5Aclose(a);
    const hid_t t2 = H5Tcopy(H5T_C_S1);
    H5Tset_size(t2, 20);
    H5Tset_strpad(t2, H5T_STR_SPACEPAD);
    std::string buf2 = spacePad;
    buf2.resize(20, ' ');
    const hid_t d = H5Dcreate2(f, "name", t2, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(H5Dwrite(d, t2, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf2.data()), 0);
    H5Dclose(d);
    H5Tclose(t1);
    H5Tclose(t2);
    H5Sclose(space);
    H5Fclose(f);
  }
  H5Input in(path);
  EXPECT_EQ(in.attributeString("/", "label"), nullTerm);
  EXPECT_EQ(in.readString("name"), spacePad);
  // Groups without creation-order tracking are listed by name.
  EXPECT_EQ(in.children("/"), (std::vector<std::string>{"name"}));
  EXPECT_EQ(in.attributeNames("/"), (std::vector<std::string>{"label"}));
}
