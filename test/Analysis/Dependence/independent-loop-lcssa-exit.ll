; RUN: %opt -passes='print<shaderjit-deps>' -disable-output %s \
; RUN:   | FileCheck --match-full-lines %s
; RUN: %opt -passes='print<shaderjit-caching>' -disable-output %s \
; RUN:   | FileCheck --match-full-lines --check-prefix=CACHE %s

; A loop of constant trip count is not divergent and controls nothing; its
; result leaves through the LCSSA phi %A, independent. The caching analysis
; caches %A: the loop runs in the loader only (step 3), and the reader needs
; neither its values nor its branch (no R).

; CHECK: divergent loops: none
; CHECK: loop:
; CHECK: independent br i1 %cmp, label %loop, label %exit
; CHECK: exit:
; CHECK-NEXT: independent %A = phi double [ %B, %loop ]
; CHECK-NEXT: dependent %C = fmul double %A, %p

; CACHE: loop:
; CACHE-NEXT: uniform %i = phi {{.*}}
; CACHE-NEXT: static %acc = phi {{.*}}
; CACHE-NEXT: static %B = fmul double %acc, %x
; CACHE: uniform br i1 %cmp, label %loop, label %exit
; CACHE: exit:
; CACHE-NEXT: cache %A = phi double [ %B, %loop ]
; CACHE-NEXT: dynamic R %C = fmul double %A, %p

define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  br label %loop
loop:
  %i = phi i32 [ 0, %entry ], [ %i1, %loop ]
  %acc = phi double [ %x, %entry ], [ %B, %loop ]
  %B = fmul double %acc, %x
  %i1 = add i32 %i, 1
  %cmp = icmp slt i32 %i1, 4
  br i1 %cmp, label %loop, label %exit
exit:
  %A = phi double [ %B, %loop ]
  %C = fmul double %A, %p
  ret double %C
}
