; RUN: %opt -passes='print<shaderjit-deps>' -disable-output %s \
; RUN:   | FileCheck --match-full-lines %s

; A parameter set of several arguments: the union of their dependence. An
; argument without "shaderjit.dependent" (%r, %v) seeds nothing.

; CHECK-LABEL: Dependence for function 'two' on {%p, %q}:
; CHECK: dependent %A = fmul double %p, %x
; CHECK-NEXT: dependent %B = fmul double %q, %x
; CHECK-NEXT: independent %C = fmul double %r, %x
; CHECK: join:
; CHECK-NEXT: dependent %D = phi double [ %C, %then ], [ %x, %entry ]
define double @two(double "shaderjit.dependent" %p, double "shaderjit.dependent" %q, double %r, double "shaderjit.pixel" %x) {
entry:
  %A = fmul double %p, %x
  %B = fmul double %q, %x
  %C = fmul double %r, %x
  %c = fcmp ogt double %q, 0.0
  br i1 %c, label %then, label %join
then:
  br label %join
join:
  %D = phi double [ %C, %then ], [ %x, %entry ]
  %s = fadd double %A, %B
  %t = fadd double %s, %D
  ret double %t
}

; CHECK-LABEL: Dependence for function 'three' on {%p, %q, %r}:
; CHECK: dependent %A = fmul double %r, %x
; CHECK-NEXT: independent %B = fmul double %v, %x
; CHECK: then (controlled):
; CHECK: join:
; CHECK-NEXT: dependent %C = phi double [ %B, %then ], [ %x, %entry ]
; CHECK-NEXT: dependent %D = fadd double %p, %q
define double @three(double "shaderjit.dependent" %p, double "shaderjit.dependent" %q, double "shaderjit.dependent" %r, double %v, double "shaderjit.pixel" %x) {
entry:
  %A = fmul double %r, %x
  %B = fmul double %v, %x
  %c = fcmp ogt double %r, %x
  br i1 %c, label %then, label %join
then:
  br label %join
join:
  %C = phi double [ %B, %then ], [ %x, %entry ]
  %D = fadd double %p, %q
  %s = fadd double %A, %C
  %t = fadd double %s, %D
  ret double %t
}
