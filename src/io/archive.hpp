#pragma once
// Archives over the checkpoint file (io/checkpoint.hpp), so that a
// structure's checkpointed fields are listed once, in one visitor that both
// the writer and the reader run:
//
//   template <class Archive, class S>  // S: Foo or const Foo
//     requires state_of<S, Foo>
//   void fields(Archive& ar, S& s) {
//     ar.pod(s.time);            // as its bytes
//     ar.vec(s.x);               // a vector of trivially copyable elements
//     ar.flag(s.active);         // a bool as one byte
//     ar.u64(s.count);           // a size_t as 8 bytes
//     ar.items(s.names, [&](auto& n) { ar.str(n); });  // a vector of anything
//   }
//   SaveArchive out(writer);  fields(out, std::as_const(foo));
//   LoadArchive in(reader);   fields(in, foo);
//
// `Archive::loading` tells the two apart where a field is not plain state
// (a value checked against the reader's own instead of restored, a default
// for an older format). The byte layout is that of the BinaryWriter calls:
// pod() and vec() write exactly what BinaryWriter::pod() and vec() write.
#include <concepts>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "io/checkpoint.hpp"

namespace dfmdem {

// S is T or const T (a visitor's state parameter, saved or loaded).
template <class S, class T>
concept state_of = std::same_as<std::remove_const_t<S>, T>;

class SaveArchive {
 public:
  static constexpr bool loading = false;
  explicit SaveArchive(BinaryWriter& w) : w_(w) {}

  template <class T>
  void pod(const T& v) { w_.pod(v); }
  template <class T>
  void vec(const std::vector<T>& v) { w_.vec(v); }
  void str(const std::string& s) { w_.str(s); }
  // v stored as a Stored (a narrower or fixed-width integer).
  template <class Stored, class T>
  void as(const T& v) { w_.pod(static_cast<Stored>(v)); }
  void flag(bool b) { as<std::uint8_t>(b); }
  template <class T>
  void i32(const T& v) { as<std::int32_t>(v); }
  template <class T>
  void u64(const T& v) { as<std::uint64_t>(v); }
  // An enumeration stored as a Stored; the reader checks it is at most `last`.
  template <class Stored, class E>
  void enumerated(const E& v, E /*last*/, const char* /*what*/) { as<Stored>(v); }

  // A vector of any elements: its size, then each(element) for each.
  template <class V, class F>
  void items(const V& v, F&& each) {
    w_.pod(static_cast<std::uint64_t>(v.size()));
    for (const auto& x : v) each(x);
  }

  void begin(const std::string& section) { w_.begin_section(section); }
  void end() { w_.end_section(); }
  BinaryWriter& writer() { return w_; }

 private:
  BinaryWriter& w_;
};

class LoadArchive {
 public:
  static constexpr bool loading = true;
  explicit LoadArchive(BinaryReader& r) : r_(r) {}

  template <class T>
  void pod(T& v) { r_.pod(v); }
  template <class T>
  void vec(std::vector<T>& v) { r_.vec(v); }
  void str(std::string& s) { s = r_.str(); }
  template <class Stored, class T>
  void as(T& v) { v = static_cast<T>(r_.get<Stored>()); }
  void flag(bool& b) { b = r_.get<std::uint8_t>() != 0; }
  template <class T>
  void i32(T& v) { as<std::int32_t>(v); }
  template <class T>
  void u64(T& v) { as<std::uint64_t>(v); }
  // Fails "unknown <what> <value>" unless 0 <= value <= last.
  template <class Stored, class E>
  void enumerated(E& v, E last, const char* what) {
    const Stored s = r_.get<Stored>();
    bool bad = s > static_cast<Stored>(last);
    if constexpr (std::is_signed_v<Stored>) bad = bad || s < 0;
    if (bad) unknown(what, static_cast<long long>(s));
    v = static_cast<E>(s);
  }

  // Replaces v by as many default elements as stored, each read by each().
  // A bad count fails on reading past the section, not on allocating.
  template <class V, class F>
  void items(V& v, F&& each) {
    const auto n = r_.get<std::uint64_t>();
    v.clear();
    for (std::uint64_t k = 0; k < n; ++k) each(v.emplace_back());
  }

  void begin(const std::string& section) { r_.begin_section(section); }
  void end() { r_.end_section(); }
  BinaryReader& reader() { return r_; }
  [[noreturn]] void fail(const std::string& what) const { r_.fail(what); }

 private:
  [[noreturn]] void unknown(const char* what, long long value) const;
  BinaryReader& r_;
};

}  // namespace dfmdem
