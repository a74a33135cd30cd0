; RUN: %opt -passes='print<shaderjit-caching>' -disable-output %s \
; RUN:   | FileCheck --match-full-lines %s

; Step 3: only operands of reader-live code are cached, so cached values are
; maximal; a subexpression is cached too only when the reader uses it itself
; (the paper's footnote 1).

; A value under an independent branch is cached in its own block.
; CHECK-LABEL: Caching for function 'in_its_block':
; CHECK: then:
; CHECK-NEXT: cache %A = fmul double %x, %x
; CHECK-NEXT: dynamic R %B = fmul double %A, %p
; CHECK: join:
; CHECK-NEXT: dynamic R %C = phi double [ %B, %then ], [ 0.000000e+00, %entry ]
define double @in_its_block(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %c = fcmp ogt double %x, 0.0
  br i1 %c, label %then, label %join
then:
  %A = fmul double %x, %x
  %B = fmul double %A, %p
  br label %join
join:
  %C = phi double [ %B, %then ], [ 0.0, %entry ]
  ret double %C
}

; (x*x + y*y) * p: the sum is cached, its operands are static.
; CHECK-LABEL: Caching for function 'maximal':
; CHECK-NEXT: reader channels: r
; CHECK-NEXT: entry:
; CHECK-NEXT: static %B = fmul double %x, %x
; CHECK-NEXT: static %C = fmul double %y, %y
; CHECK-NEXT: cache %A = fadd double %B, %C
; CHECK-NEXT: dynamic R %D = fmul double %A, %p
define double @maximal(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double "shaderjit.pixel" %y) {
entry:
  %B = fmul double %x, %x
  %C = fmul double %y, %y
  %A = fadd double %B, %C
  %D = fmul double %A, %p
  ret double %D
}

; %B is part of the cached %A and used by dynamic code directly: both are
; cached.
; CHECK-LABEL: Caching for function 'footnote_1':
; CHECK-NEXT: reader channels: r
; CHECK-NEXT: entry:
; CHECK-NEXT: cache %B = fmul double %x, %x
; CHECK-NEXT: cache %A = fadd double %B, %y
define double @footnote_1(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double "shaderjit.pixel" %y) {
entry:
  %B = fmul double %x, %x
  %A = fadd double %B, %y
  %C = fmul double %A, %p
  %D = fmul double %B, %p
  %E = fadd double %C, %D
  ret double %E
}
