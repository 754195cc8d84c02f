# A short protocol for the tests: every phase, one questionnaire of each kind.
version: 1
title: Test study
scenario: ../../../scenarios/dip_or_place.yaml
condition: lab_test
consent: {title: Consent, text: "Do you agree?"}
introduction: {title: Introduction, text: The task.}
tutorial: {title: Tutorial, text: Follow the steps.}
practice: {title: Practice, text: Try it., time_limit_s: 0.5}
task: {title: Task, text: Teach it., time_limit_s: 600}
questionnaires: [../../../scenarios/questionnaires/sus.yaml, ../../../scenarios/questionnaires/nasa_tlx.yaml]
thanks: {title: Thanks, text: Done.}
