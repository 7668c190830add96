# expect: chem_unbalanced_reaction.yaml:12:21: kinetics.minerals[0].reactions[0].reaction
# expect: does not balance element H (off by 0.5)
scenario: batch
chemistry:
  components: [Na, Cl, C, Fe(3), Fe(2), C(-4)]
kinetics:
  minerals:
    - phase: Hematite
      area: 1 m2
      reactions:
        - name: reductive
          reaction: "Fe2O3 + 0.25 CH4 + 3.5 H+ = 2 Fe+2 + 0.25 CO3-2 + 2 H2O"
          rate: {affinity: {none: true}, mechanisms: [{log10_k25: -9, activities: {CH4: 1}}]}
