#pragma once
// A 3-vector over any scalar (float, double, Boost.Multiprecision). The core keeps its own
// tiny type so that it compiles for every scalar without Eigen's NumTraits machinery and
// so that the per-period step touches nothing but stack values.

#include <cmath>  // std::sqrt of norm(), for whichever header includes this one first

namespace nurbs {

template <class Scalar>
struct Vec3 {
  Scalar x{0}, y{0}, z{0};

  constexpr Vec3() = default;
  constexpr Vec3(Scalar x_, Scalar y_, Scalar z_) : x(x_), y(y_), z(z_) {}

  constexpr Vec3& operator+=(const Vec3& o) {
    x += o.x;
    y += o.y;
    z += o.z;
    return *this;
  }
  constexpr Vec3& operator-=(const Vec3& o) {
    x -= o.x;
    y -= o.y;
    z -= o.z;
    return *this;
  }
  constexpr Vec3& operator*=(const Scalar& s) {
    x *= s;
    y *= s;
    z *= s;
    return *this;
  }

  friend constexpr Vec3 operator+(Vec3 a, const Vec3& b) { return a += b; }
  friend constexpr Vec3 operator-(Vec3 a, const Vec3& b) { return a -= b; }
  friend constexpr Vec3 operator*(Vec3 a, const Scalar& s) { return a *= s; }
  friend constexpr Vec3 operator*(const Scalar& s, Vec3 a) { return a *= s; }
  friend constexpr Vec3 operator-(const Vec3& a) { return Vec3(-a.x, -a.y, -a.z); }
};

template <class Scalar>
constexpr Scalar dot(const Vec3<Scalar>& a, const Vec3<Scalar>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

template <class Scalar>
constexpr Vec3<Scalar> cross(const Vec3<Scalar>& a, const Vec3<Scalar>& b) {
  return Vec3<Scalar>(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}

/// Euclidean length (units of the vector).
template <class Scalar>
Scalar norm(const Vec3<Scalar>& a) {
  using std::sqrt;
  return sqrt(dot(a, a));
}

}  // namespace nurbs
