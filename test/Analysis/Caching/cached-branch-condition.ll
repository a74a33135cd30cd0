; RUN: %opt -passes='print<shaderjit-caching>' -disable-output %s \
; RUN:   | FileCheck --match-full-lines %s

; Step 2: the reader needs the branch on the pixel-only i1 %A, whose arm and
; join depend on %p; the condition is independent and per pixel, so it is
; cached (and the branch kept). Also read by CacheLayoutTest.BooleanTakesOneByte.

; CHECK: entry:
; CHECK-NEXT: cache %A = fcmp ogt double %x, 0.000000e+00
; CHECK-NEXT: static R br i1 %A, label %then, label %join
; CHECK-NOT: cache {{.*}}

define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %A = fcmp ogt double %x, 0.0
  br i1 %A, label %then, label %join
then:
  %B = fmul double %p, 2.0
  br label %join
join:
  %C = phi double [ %B, %then ], [ %p, %entry ]
  ret double %C
}
