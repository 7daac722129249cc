/* granflow_fem.h - v0.1.0 - public domain / MIT - finite elements for silo filling and discharge

   Finite elements of thesis ch. 5: 4-node quadrilaterals for the static (filling) and dynamic
   (discharge) states of a silo with Coulomb wall friction and the viscous elasto-plastic
   double-shearing model, with its own dense, banded and skyline storage and solvers.
   Includes granflow.h.

   DO THIS
   -------
     #define GRANFLOW_IMPLEMENTATION      in exactly ONE C or C++ file
     #include "granflow_fem.h"

   (The module is being written; see the issue tracker. Only its conventions are fixed here.)

   CONVENTIONS: those of granflow.h; silo: x horizontal from the axis of symmetry, y vertical up,
   bin of half-width b above a symmetric hopper; the mesh covers the half x >= 0. SI units.
*/
#ifndef GRANFLOW_FEM_H
#define GRANFLOW_FEM_H
#include "granflow.h"
#if !defined(GRANFLOW_VERSION) || GRANFLOW_VERSION < 100
#error "granflow_fem.h needs granflow.h version 0.1.0 or newer next to it"
#endif
#ifdef __cplusplus
extern "C" {
#endif

/* =============================================================================================
   BEGIN SECTION: LINEAR ALGEBRA declarations (dense, banded, skyline storage; RCM; export)
   ========================================================================================== */

/* ===== END SECTION: LINEAR ALGEBRA declarations ===== */

/* =============================================================================================
   BEGIN SECTION: ELEMENTS AND STATIC SILO declarations (mesh, Q4, constitutive, walls, filling)
   ========================================================================================== */

/* ===== END SECTION: ELEMENTS AND STATIC SILO declarations ===== */

/* =============================================================================================
   BEGIN SECTION: DISCHARGE declarations (dynamic viscous elasto-plastic flow)
   ========================================================================================== */

/* ===== END SECTION: DISCHARGE declarations ===== */

#ifdef __cplusplus
}
#endif
#endif /* GRANFLOW_FEM_H */

#if defined(GRANFLOW_IMPLEMENTATION) && !defined(GRANFLOW_FEM_IMPL_INCLUDED)
#define GRANFLOW_FEM_IMPL_INCLUDED
#ifdef __cplusplus
extern "C" {
#endif

/* =============================================================================================
   BEGIN SECTION: LINEAR ALGEBRA implementation
   ========================================================================================== */

/* ===== END SECTION: LINEAR ALGEBRA implementation ===== */

/* =============================================================================================
   BEGIN SECTION: ELEMENTS AND STATIC SILO implementation
   ========================================================================================== */

/* ===== END SECTION: ELEMENTS AND STATIC SILO implementation ===== */

/* =============================================================================================
   BEGIN SECTION: DISCHARGE implementation
   ========================================================================================== */

/* ===== END SECTION: DISCHARGE implementation ===== */

#ifdef __cplusplus
}
#endif
#endif /* GRANFLOW_IMPLEMENTATION */
/* Licence: see the end of granflow.h (dual MIT / public domain). */
