; RUN: %opt -passes='print<shaderjit-caching>' -disable-output %s \
; RUN:   | FileCheck --match-full-lines %s

; The four classes (steps 3 and 6): what depends on P is dynamic and
; reader-live (R); what depends on neither P nor a per-pixel input is
; uniform, recomputed by the reader and never cached; an independent
; per-pixel operand of reader-live code is cached; the rest is static.

; CHECK-LABEL: Caching for function 'dynamic':
; CHECK-NEXT: reader channels: r
; CHECK-NEXT: entry:
; CHECK-NEXT: dynamic R %A = fmul double %p, %p
; CHECK-NEXT: dynamic R %B = fadd double %A, 1.000000e+00
define double @dynamic(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %A = fmul double %p, %p
  %B = fadd double %A, 1.0
  ret double %B
}

; CHECK-LABEL: Caching for function 'all_four':
; CHECK: static %A = fmul double %x, %u
; CHECK-NEXT: cache %B = fadd double %A, %x
; CHECK-NEXT: dynamic R %C = fmul double %B, %p
; CHECK-NEXT: uniform R %U = fmul double %u, 3.000000e+00
; CHECK-NEXT: dynamic R %D = fadd double %C, %U
define double @all_four(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %A = fmul double %x, %u
  %B = fadd double %A, %x
  %C = fmul double %B, %p
  %U = fmul double %u, 3.0
  %D = fadd double %C, %U
  ret double %D
}

; A uniform value is recomputed even where dynamic code uses it.
; CHECK-LABEL: Caching for function 'uniform_operand':
; CHECK: uniform R %B = fmul double %u, %u
; CHECK-NEXT: uniform R %A = call double @llvm.sqrt.f64(double %B)
; CHECK-NOT: cache {{.*}}
; CHECK: dynamic R ret double %D
declare double @llvm.sqrt.f64(double)
define double @uniform_operand(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %B = fmul double %u, %u
  %A = call double @llvm.sqrt.f64(double %B)
  %C = fmul double %A, %p
  %D = fmul double %C, %x
  ret double %D
}

; A uniform branch condition the reader needs is recomputed too.
; CHECK-LABEL: Caching for function 'uniform_condition':
; CHECK: uniform R %A = fcmp ogt double %u, 0.000000e+00
; CHECK-NEXT: uniform R br i1 %A, label %then, label %join
define double @uniform_condition(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %A = fcmp ogt double %u, 0.0
  br i1 %A, label %then, label %join
then:
  %B = fmul double %p, %x
  br label %join
join:
  %C = phi double [ %B, %then ], [ %p, %entry ]
  ret double %C
}

; Uniform is the complement of VaryingAnalysis, seeded with P and the
; per-pixel inputs: %C joins a branch on the pixel input %x, so it varies
; (it is no longer uniform) although it does not depend on %p.
; CHECK-LABEL: Caching for function 'varying':
; CHECK: static %A = fmul double %x, %u
; CHECK-NEXT: uniform %B = fmul double %u, %u
; CHECK: join:
; CHECK-NEXT: static %C = phi double [ %B, %then ], [ 2.000000e+00, %entry ]
; CHECK-NEXT: cache %D = fadd double %C, %A
define double @varying(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %A = fmul double %x, %u
  %B = fmul double %u, %u
  %c = fcmp ogt double %x, 0.0
  br i1 %c, label %then, label %join
then:
  br label %join
join:
  %C = phi double [ %B, %then ], [ 2.0, %entry ]
  %D = fadd double %C, %A
  %E = fmul double %D, %p
  ret double %E
}
