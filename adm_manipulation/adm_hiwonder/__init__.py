"""The stock JetRover's arm behind the interfaces the skill executor speaks (see adm_hiwonder.node)."""
