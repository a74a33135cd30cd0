; RUN: %opt -passes='print<shaderjit-deps>' -disable-output %s \
; RUN:   | FileCheck --match-full-lines %s

; Rule 2: a phi at a join of a dependent branch is dependent when its
; incoming values are not all one value, even if none of them depends on P.
; Rule 4: the blocks the branch controls are controlled; its join is not.

; CHECK-LABEL: Dependence for function 'dependent_join' on {%p}:
; CHECK: then (controlled):
; CHECK-NEXT: independent %B = fmul double %x, %x
; CHECK: join:
; CHECK-NEXT: dependent %A = phi double [ %B, %then ], [ %u, %entry ]
define double @dependent_join(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %c = fcmp ogt double %p, 0.0
  br i1 %c, label %then, label %join
then:
  %B = fmul double %x, %x
  br label %join
join:
  %A = phi double [ %B, %then ], [ %u, %entry ]
  ret double %A
}

; The join %inner of an independent branch nested in the dependent region is
; no join of the dependent branch: %A stays independent (the paper's AST
; analysis would mark it). %B at the dependent branch's join is dependent.
; CHECK-LABEL: Dependence for function 'nested_independent_join' on {%p}:
; CHECK: region (controlled):
; CHECK-NEXT: independent %d = fcmp ogt double %x, 0.000000e+00
; CHECK: left (controlled):
; CHECK: right (controlled):
; CHECK: inner (controlled):
; CHECK-NEXT: independent %A = phi double [ %x, %left ], [ %u, %right ]
; CHECK: exit:
; CHECK-NEXT: dependent %B = phi double [ %A, %inner ], [ 0.000000e+00, %entry ]
define double @nested_independent_join(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %c = fcmp ogt double %p, 0.0
  br i1 %c, label %region, label %exit
region:
  %d = fcmp ogt double %x, 0.0
  br i1 %d, label %left, label %right
left:
  br label %inner
right:
  br label %inner
inner:
  %A = phi double [ %x, %left ], [ %u, %right ]
  br label %exit
exit:
  %B = phi double [ %A, %inner ], [ 0.0, %entry ]
  ret double %B
}

; An independent branch controls nothing and its phi is independent.
; CHECK-LABEL: Dependence for function 'independent_branch' on {%p}:
; CHECK: independent %c = fcmp ogt double %x, %u
; CHECK: then:
; CHECK: join:
; CHECK-NEXT: independent %A = phi double [ %x, %then ], [ %u, %entry ]
; CHECK-NEXT: dependent %B = fmul double %A, %p
define double @independent_branch(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %c = fcmp ogt double %x, %u
  br i1 %c, label %then, label %join
then:
  br label %join
join:
  %A = phi double [ %x, %then ], [ %u, %entry ]
  %B = fmul double %A, %p
  ret double %B
}

; A phi with one value on every entry does not select by the branch.
; CHECK-LABEL: Dependence for function 'one_value_join' on {%p}:
; CHECK: t:
; CHECK-NEXT: independent %ph = phi double [ %v, %a ], [ %v, %b ]
; CHECK-NEXT: dependent %q = phi double [ 1.000000e+00, %a ], [ 2.000000e+00, %b ]
define double @one_value_join(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %v = fmul double %x, %u
  %c = fcmp olt double %x, %p
  br i1 %c, label %a, label %b
a:
  br label %t
b:
  br label %t
t:
  %ph = phi double [ %v, %a ], [ %v, %b ]
  %q = phi double [ 1.0, %a ], [ 2.0, %b ]
  %r = fmul double %ph, %q
  ret double %r
}
