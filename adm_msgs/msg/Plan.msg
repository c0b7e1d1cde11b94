# A validated skill sequence P_t = (a_1, ..., a_H).
Header header
PlanStep[] steps
string backend               # policy, openai_responses, openai_chat
