/* granflow_moc.h - v0.1.0 - public domain / MIT - method of characteristics in a wedge hopper

   The method of characteristics of thesis ch. 4 for the plane double-shearing stress and
   velocity fields in a wedge hopper. Includes granflow.h.

   DO THIS
   -------
     #define GRANFLOW_IMPLEMENTATION      in exactly ONE C or C++ file
     #include "granflow_moc.h"

   (The module is being written; see the issue tracker. Only its conventions are fixed here.)

   CONVENTIONS: those of granflow.h: x up the axis, apex at the origin, wall y = x tan theta_w,
   gravity -x, passive state (psi = 0 on the axis). SI units, radians.
*/
#ifndef GRANFLOW_MOC_H
#define GRANFLOW_MOC_H
#include "granflow.h"
#if !defined(GRANFLOW_VERSION) || GRANFLOW_VERSION < 100
#error "granflow_moc.h needs granflow.h version 0.1.0 or newer next to it"
#endif
#ifdef __cplusplus
extern "C" {
#endif

#ifdef __cplusplus
}
#endif
#endif /* GRANFLOW_MOC_H */

#if defined(GRANFLOW_IMPLEMENTATION) && !defined(GRANFLOW_MOC_IMPL_INCLUDED)
#define GRANFLOW_MOC_IMPL_INCLUDED
#ifdef __cplusplus
extern "C" {
#endif

#ifdef __cplusplus
}
#endif
#endif /* GRANFLOW_IMPLEMENTATION */
/* Licence: see the end of granflow.h (dual MIT / public domain). */
